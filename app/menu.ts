// The control menu (report section 4.3): a lil-gui panel in the top-left corner that
// collapses to one small button. It edits a copy of the settings and asks the app before
// each change takes effect; a refused change (a method this browser cannot run) snaps back.
import GUI, { type Controller, type OptionController } from 'lil-gui';
import { SPLIT_MODES } from '../src/core/prepared-model';
import { CAMERA_MODE_LABELS, CAMERA_MODES, MAX_LOAD, SHADINGS, SPLIT_LABELS, type SettingKey, type Settings } from './settings';

export interface MethodChoice {
  id: string;
  label: string;
  description: string;
  /** Why this browser cannot run it, or null. */
  reason: string | null;
}

export interface MenuHandlers {
  /** Applies a change; returns false to refuse it (the menu then shows the old value). */
  change<K extends SettingKey>(key: K, value: Settings[K]): boolean;
  pickFile(): void;
}

/** The bound object: the settings as lil-gui edits them (a checkbox for the background). */
interface MenuModel extends Omit<Settings, 'bg'> {
  dark: boolean;
  loadModel: () => void;
}

const TITLE_OPEN = 'octosort';
const TITLE_CLOSED = '\u2630 octosort';

export class Menu {
  readonly gui: GUI;
  /** Where the statistics panel puts its rows. */
  readonly statsContainer: HTMLElement;
  private readonly model: MenuModel;
  /** The values in effect: what a refused change goes back to. */
  private readonly committed: Settings;
  private readonly controllers = new Map<string, Controller>();
  private readonly sceneController: OptionController;

  constructor(container: HTMLElement, settings: Settings, methods: readonly MethodChoice[], scenes: readonly string[], private readonly handlers: MenuHandlers) {
    this.committed = { ...settings };
    const { bg, ...rest } = settings;
    this.model = { ...rest, dark: bg === 'dark', loadModel: () => handlers.pickFile() };
    const gui = new GUI({ container, title: TITLE_OPEN, width: 290 });
    gui.domElement.id = 'menu-gui';
    // Collapsed, the panel is its title bar only; the CSS shrinks that to fit its text.
    gui.onOpenClose((g) => {
      if (g === gui) gui.title(gui._closed ? TITLE_CLOSED : TITLE_OPEN);
    });
    this.gui = gui;
    // On a phone the open menu would cover most of the view.
    if (window.innerWidth < 600) gui.close();

    const methodOptions: Record<string, string> = {};
    for (const m of methods) methodOptions[m.reason ? `${m.id} (unavailable: ${m.reason})` : m.id] = m.id;
    const method = this.bind('method', gui.add(this.model, 'method', methodOptions).name('Method')) as OptionController;
    // lil-gui has no per-option disable; its <select> is ours to mark up.
    [...method.$select.options].forEach((o, i) => {
      const m = methods[i];
      o.disabled = !!m.reason;
      o.title = m.reason ? `Not available in this browser: ${m.reason}` : `${m.label}: ${m.description}`;
    });

    const cameraOptions: Record<string, string> = {};
    for (const c of CAMERA_MODES) cameraOptions[CAMERA_MODE_LABELS[c]] = c;
    this.bind('camera', gui.add(this.model, 'camera', cameraOptions).name('Camera'));
    this.bind('alpha', gui.add(this.model, 'alpha', 0, 1, 0.01).name('Alpha'));
    const dark = gui.add(this.model, 'dark').name('Dark background');
    dark.onChange((v: boolean) => this.propose('bg', v ? 'dark' : 'light', dark));
    this.controllers.set('dark', dark);
    this.bind('load', gui.add(this.model, 'load', 1, MAX_LOAD, 1).name('Load multiplier'));
    this.sceneController = this.bind('scene', gui.add(this.model, 'scene', [...scenes]).name('Scene')) as OptionController;
    this.bind('shading', gui.add(this.model, 'shading', [...SHADINGS]).name('Shading'));
    const splitOptions: Record<string, string> = {};
    for (const m of SPLIT_MODES) splitOptions[SPLIT_LABELS[m]] = m;
    const prepare = this.bind('prepare', gui.add(this.model, 'prepare', splitOptions).name('Preprocess'));
    prepare.domElement.title = 'Split long and intersecting triangles before building the orders (runs in a worker)';
    gui.add(this.model, 'loadModel').name('Load model\u2026 (or drop a file)');

    const compare = gui.addFolder('Compare with ground truth');
    this.bind('compare', compare.add(this.model, 'compare').name('Split view'));
    this.bind('heatmap', compare.add(this.model, 'heatmap').name('Error heat map'));

    const stats = gui.addFolder('Statistics');
    this.statsContainer = stats.$children;

    // The benchmark, and the examples that use only the published package (npm start serves them).
    for (const [href, text] of [['bench.html', 'Benchmark'], ['examples/three/', 'three.js example'], ['examples/three-scene/', 'three.js scene example'], ['examples/webgl/', 'Raw WebGL2 example']]) {
      const link = document.createElement('a');
      link.className = 'menu-link';
      link.href = href;
      link.textContent = `${text} \u2192`;
      gui.$children.appendChild(link);
    }
  }

  /** Shows `value` without treating it as a user change (the app changed it). */
  set<K extends SettingKey>(key: K, value: Settings[K]): void {
    this.committed[key] = value;
    if (key === 'bg') {
      this.model.dark = value === 'dark';
      this.controllers.get('dark')?.updateDisplay();
      return;
    }
    (this.model as unknown as Record<string, unknown>)[key] = value;
    this.controllers.get(key)?.updateDisplay();
  }

  setScenes(names: readonly string[]): void {
    this.sceneController.options([...names]);
  }

  private bind<K extends Exclude<SettingKey, 'bg'>>(key: K, c: Controller): Controller {
    this.controllers.set(key, c);
    c.onChange((v: Settings[K]) => this.propose(key, v, c));
    return c;
  }

  private propose<K extends SettingKey>(key: K, value: Settings[K], c: Controller): void {
    if (value === this.committed[key]) return;
    if (this.handlers.change(key, value)) {
      this.committed[key] = value;
      return;
    }
    this.set(key, this.committed[key]);
    c.updateDisplay();
  }
}
