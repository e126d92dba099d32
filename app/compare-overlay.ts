// The compare view's page side: labels for the two halves, the divider, the live error
// figure and the heat map, drawn over the canvas. The overlay never takes pointer events, so
// the camera keeps working through it.
import type { ImageError } from '../src/core/metrics';
import type { RgbaImage } from '../src/core/image';

export class CompareOverlay {
  private readonly root: HTMLElement;
  private readonly left: HTMLElement;
  private readonly right: HTMLElement;
  private readonly figure: HTMLElement;
  private readonly heat: HTMLCanvasElement;
  private heatImage: ImageData | null = null;
  private shownFor = '';

  constructor() {
    this.root = div('compare');
    this.root.hidden = true;
    // The heat map marks only the pixels over the error threshold, opaque, and is transparent
    // everywhere else (errorOverlay), so the two halves under it stay exactly as rendered.
    this.heat = document.createElement('canvas');
    this.heat.className = 'compare-heat';
    this.heat.hidden = true;
    this.left = div('compare-label compare-left');
    this.right = div('compare-label compare-right');
    this.figure = div('compare-figure');
    this.figure.id = 'compare-figure';
    this.root.append(div('compare-divider'), this.left, this.right, this.figure);
    document.body.append(this.heat, this.root);
  }

  /** Called every compare frame: cheap unless the method changed or the view was hidden. */
  show(methodId: string, truthId: string): void {
    if (!this.root.hidden && this.shownFor === methodId) return;
    this.shownFor = methodId;
    this.left.textContent = `\u2190 ${methodId}`;
    this.right.textContent = `${truthId} (ground truth) \u2192`;
    this.figure.textContent = 'measuring\u2026';
    this.root.hidden = false;
  }

  hide(): void {
    this.root.hidden = true;
    this.heat.hidden = true;
    this.heatImage = null;
  }

  get figureText(): string {
    return this.figure.textContent ?? '';
  }

  setError(e: ImageError): void {
    const pct = e.pctOver2 < 0.01 && e.pctOver2 > 0 ? '<0.01' : e.pctOver2.toFixed(2);
    this.figure.textContent = `error vs ground truth: MAE ${e.mae.toFixed(3)}/255, ${pct}% of ${e.pixels.toLocaleString('en-US')} covered pixels off by more than 2/255`;
  }

  /** null hides the heat map (its checkbox is off). */
  setHeatmap(img: RgbaImage | null): void {
    this.heat.hidden = !img;
    if (!img) return;
    if (this.heat.width !== img.width || this.heat.height !== img.height) {
      this.heat.width = img.width;
      this.heat.height = img.height;
      this.heatImage = null;
    }
    this.heatImage ??= new ImageData(img.width, img.height);
    this.heatImage.data.set(img.data);
    this.heat.getContext('2d')!.putImageData(this.heatImage, 0, 0);
  }
}

function div(className: string): HTMLDivElement {
  const d = document.createElement('div');
  d.className = className;
  return d;
}
