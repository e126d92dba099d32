// bench-three.html: the three.js rows of the benchmark (bench/three-harness.ts) on this device.
// `octosort bench --backend three` drives it through window.octosortThreeBench; it has no
// form of its own (bench.html is the interactive page for the project's methods).
import * as THREE from 'three';
import { GlContext } from '../src/gl/context';
import { loadScene } from '../src/io/scenes';
import '../src/methods/all';
import { base64ToBytes } from '../app/base64';
import { threeBenchMarkdown } from './three-report';
import { runThreeBenchmark, type ThreeBenchOptions } from './three-harness';
import type { BenchConfig, BenchReport } from './types';

/** A model file for the scene (what `--scene PATH` sends), base64. */
export interface ThreeBenchFile {
  name: string;
  base64: string;
}

export interface ThreeBenchPageApi {
  run(config: BenchConfig, file?: ThreeBenchFile | null, options?: ThreeBenchOptions): Promise<BenchReport>;
}

const status = document.getElementById('status')!;
const threeCanvas = document.createElement('canvas');
const peelCanvas = document.createElement('canvas');
threeCanvas.width = threeCanvas.height = peelCanvas.width = peelCanvas.height = 1;
document.getElementById('stage')!.append(threeCanvas, peelCanvas);
const renderer = new THREE.WebGLRenderer({ canvas: threeCanvas, antialias: false, alpha: false, powerPreference: 'high-performance' });
// The project's frames are linear (no sRGB encoding, no tone mapping): the same pixels as peel's.
renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
renderer.setClearColor(0x000000, 1);
const peelCtx = new GlContext(peelCanvas);
let running = false;

async function run(config: BenchConfig, file?: ThreeBenchFile | null, options: ThreeBenchOptions = {}): Promise<BenchReport> {
  if (running) throw new Error('a benchmark is already running');
  running = true;
  const progress = (s: string) => {
    status.textContent = s;
    (window as unknown as { __benchProgress?: (s: string) => void }).__benchProgress?.(s);
  };
  try {
    progress(`loading scene ${config.scene}`);
    const data = file ? { name: file.name, data: base64ToBytes(file.base64).buffer as ArrayBuffer } : undefined;
    const scene = await loadScene(config.scene, data);
    const report = await runThreeBenchmark(renderer, peelCtx, scene, config, options, progress);
    status.textContent = `done: ${report.results.length} results`;
    document.getElementById('results')!.textContent = threeBenchMarkdown(report);
    return report;
  } finally {
    running = false;
  }
}

(window as unknown as { octosortThreeBench: ThreeBenchPageApi }).octosortThreeBench = { run };
document.title = 'octosort three.js benchmark: ready';
