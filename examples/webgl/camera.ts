import { mat4 } from 'gl-matrix';

/**
 * An orbit camera (drag to turn, wheel to zoom) around the origin, or fixed matrices from the
 * URL hash (`#view=16 numbers&projection=16 numbers`, column-major) so a view can be shared
 * and reproduced exactly.
 */
export class OrbitCamera {
  yaw = 35;
  pitch = 20;
  distance = 2.6;
  readonly view = mat4.create() as Float32Array;
  readonly projection = mat4.create() as Float32Array;
  private fixed = false;

  constructor(canvas: HTMLCanvasElement, private readonly onChange: () => void) {
    const hash = new URLSearchParams(location.hash.slice(1));
    const view = numbers(hash.get('view')), projection = numbers(hash.get('projection'));
    if (view && projection) {
      this.view.set(view);
      this.projection.set(projection);
      this.fixed = true;
      return;
    }
    canvas.addEventListener('pointermove', (e) => {
      if (!(e.buttons & 1)) return;
      this.yaw -= e.movementX * 0.4;
      this.pitch = Math.max(-89, Math.min(89, this.pitch + e.movementY * 0.4));
      onChange();
    });
    canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.distance = Math.max(0.05, this.distance * Math.exp(e.deltaY * 0.001));
      onChange();
    }, { passive: false });
  }

  update(aspect: number): void {
    if (this.fixed) return;
    const y = (this.yaw * Math.PI) / 180, p = (this.pitch * Math.PI) / 180, d = this.distance;
    mat4.lookAt(this.view, [d * Math.cos(p) * Math.sin(y), d * Math.sin(p), d * Math.cos(p) * Math.cos(y)], [0, 0, 0], [0, 1, 0]);
    mat4.perspective(this.projection, Math.PI / 3, aspect, Math.max(0.01, d - 2), d + 2);
  }
}

function numbers(text: string | null): Float32Array | null {
  const values = text?.split(',').map(Number);
  return values && values.length === 16 && values.every(Number.isFinite) ? Float32Array.from(values) : null;
}
