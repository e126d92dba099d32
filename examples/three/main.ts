// octosort/three example: a three.js scene (OrbitControls, lil-gui, lights, MeshStandardMaterial)
// with transparent meshes, switchable between three's own transparency (FrontSide, DoubleSide)
// and octosort, with the frame time and renderer.info shown. Served by `npm start` at
// /examples/three/. Your own glTF/GLB (without Draco) can be dropped on the page.
import GUI from 'lil-gui';
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { loadScene } from '../../src/io/scenes';
import { octosort, type OctosortMesh } from '../../src/three/index';

type Mode = 'octosort' | 'three DoubleSide' | 'three FrontSide';
const settings = { mode: 'octosort' as Mode, scene: 'default', opacity: 0.45, prepare: 'none' as 'none' | 'intersections', autoRotate: true };
// ?mode=double|front|octosort&scene=NAME&rotate=0 (for links and screenshots).
const query = new URLSearchParams(location.search);
settings.mode = ({ double: 'three DoubleSide', front: 'three FrontSide' } as Record<string, Mode>)[query.get('mode') ?? ''] ?? settings.mode;
settings.scene = query.get('scene') ?? settings.scene;
settings.autoRotate = query.get('rotate') !== '0';

const canvas = document.getElementById('view') as HTMLCanvasElement;
const statsEl = document.getElementById('stats')!;
const noticeEl = document.getElementById('notice')!;
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
renderer.setPixelRatio(Math.min(devicePixelRatio, 2));
renderer.setClearColor(0x15171c);
const scene = new THREE.Scene();
scene.add(new THREE.HemisphereLight(0xddeeff, 0x202020, 0.8));
const sun = new THREE.DirectionalLight(0xffffff, 2.2);
sun.position.set(-2, 5, 3);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
camera.position.set(1.7, 1.1, 3.2);
const controls = new OrbitControls(camera, canvas);
controls.enableDamping = true;

const content = new THREE.Group();
scene.add(content);
let meshes: THREE.Mesh[] = [];
let handles: OctosortMesh[] = [];
let generation = 0;

const COLOURS = [0x4fa3ff, 0xff7a45, 0x7ddc6a, 0xe0c341, 0xc17cff];

function notice(text: string | null): void {
  noticeEl.hidden = !text;
  noticeEl.textContent = text ?? '';
}

function material(i: number): THREE.MeshStandardMaterial {
  return new THREE.MeshStandardMaterial({ color: COLOURS[i % COLOURS.length], roughness: 0.35, metalness: 0.05, transparent: true, opacity: settings.opacity, depthWrite: false, side: THREE.DoubleSide });
}

/** The project's built-in scenes (octosort/io loaders), as three meshes. */
async function projectMeshes(name: string): Promise<THREE.Mesh[]> {
  const s = await loadScene(name);
  return s.objects.map((o, i) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(o.model.mesh.positions, 3));
    g.setAttribute('normal', new THREE.BufferAttribute(o.model.mesh.normals, 3));
    g.setIndex(new THREE.BufferAttribute(o.model.mesh.indices, 1));
    const mesh = new THREE.Mesh(g, material(i));
    mesh.name = o.name;
    mesh.matrixAutoUpdate = false;
    // The project's scenes span a radius of a few units; shown at about 1.5 here.
    mesh.matrix.fromArray(o.modelMatrix).premultiply(new THREE.Matrix4().makeScale(1.5 / s.radius, 1.5 / s.radius, 1.5 / s.radius));
    return mesh;
  });
}

/** A glTF's meshes, made transparent (every material gets the chosen opacity). */
async function gltfMeshes(file: File): Promise<THREE.Mesh[]> {
  const gltf = await new GLTFLoader().parseAsync(await file.arrayBuffer(), '');
  const root = gltf.scene;
  const box = new THREE.Box3().setFromObject(root);
  const size = box.getSize(new THREE.Vector3()).length() || 1;
  root.position.sub(box.getCenter(new THREE.Vector3()));
  const wrap = new THREE.Group();
  wrap.scale.setScalar(3 / size);
  wrap.add(root);
  wrap.updateMatrixWorld(true);
  const out: THREE.Mesh[] = [];
  root.traverse((o) => {
    const m = o as THREE.Mesh;
    if (!m.isMesh) return;
    for (const mat of Array.isArray(m.material) ? m.material : [m.material]) Object.assign(mat, { transparent: true, opacity: settings.opacity, depthWrite: false, side: THREE.DoubleSide });
    out.push(m);
  });
  content.add(wrap);
  return out;
}

async function applyMode(): Promise<void> {
  const g = ++generation;
  for (const h of handles) h.dispose();
  handles = [];
  for (const m of meshes) {
    const mat = m.material as THREE.Material;
    mat.side = settings.mode === 'three FrontSide' ? THREE.FrontSide : THREE.DoubleSide;
    mat.needsUpdate = true;
  }
  if (settings.mode !== 'octosort') return;
  const errors: string[] = [];
  const made = await Promise.all(meshes.map((m) => octosort(m, { prepare: settings.prepare }).catch((e: Error) => { errors.push(e.message); return null; })));
  const ok = made.filter((h): h is OctosortMesh => h !== null);
  if (g !== generation) { ok.forEach((h) => h.dispose()); return; }
  handles = ok;
  notice(errors.length ? `${errors.length} mesh(es) drawn by three instead:\n${[...new Set(errors)].join('\n')}` : null);
}

async function load(source: string | File): Promise<void> {
  for (const h of handles) h.dispose();
  handles = [];
  content.clear();
  notice(null);
  try {
    meshes = typeof source === 'string' ? await projectMeshes(source) : await gltfMeshes(source);
    if (typeof source === 'string') for (const m of meshes) content.add(m);
    await applyMode();
  } catch (e) {
    notice(`could not load: ${(e as Error).message}`);
  }
}

const gui = new GUI({ title: 'octosort + three.js' });
gui.add(settings, 'mode', ['octosort', 'three DoubleSide', 'three FrontSide']).name('transparency').onChange(() => void applyMode());
gui.add(settings, 'scene', ['default', 'suzanne', 'teapot', 'sponge', 'bunny']).onChange((v: string) => void load(v));
gui.add(settings, 'prepare', ['none', 'intersections']).name('octosort prepare').onChange(() => void applyMode());
gui.add(settings, 'opacity', 0.05, 1, 0.01).onChange((v: number) => meshes.forEach((m) => ((m.material as THREE.Material).opacity = v)));
gui.add(settings, 'autoRotate').name('auto rotate');
const picker = Object.assign(document.createElement('input'), { type: 'file', accept: '.gltf,.glb' });
picker.addEventListener('change', () => picker.files?.[0] && void load(picker.files[0]));
gui.add({ open: () => picker.click() }, 'open').name('your glTF / GLB…');
addEventListener('dragover', (e) => e.preventDefault());
addEventListener('drop', (e) => {
  e.preventDefault();
  const f = e.dataTransfer?.files[0];
  if (f) void load(f);
});

let last = performance.now(), cpuMs = 0, frameMs = 0, shown = 0;
function frame(now: number): void {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * renderer.getPixelRatio()) || canvas.height !== Math.round(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  controls.autoRotate = settings.autoRotate;
  controls.update();
  const t0 = performance.now();
  renderer.render(scene, camera);
  const t1 = performance.now();
  // Exponential averages: the JS time of renderer.render and the display's frame interval.
  cpuMs += (t1 - t0 - cpuMs) * 0.05;
  frameMs += (now - last - frameMs) * 0.05;
  last = now;
  if (now - shown > 250) {
    shown = now;
    const info = renderer.info;
    const modes = handles.map((hd) => hd.frame.mode);
    const count = (m: string) => modes.filter((x) => x === m).length;
    statsEl.textContent = [
      `${settings.mode}`,
      `frame ${frameMs.toFixed(1)} ms (display-capped), render() CPU ${cpuMs.toFixed(2)} ms`,
      `calls ${info.render.calls}, triangles ${info.render.triangles}, programs ${info.programs?.length ?? 0}, geometries ${info.memory.geometries}`,
      handles.length ? `octosort meshes: ${count('outside')} outside (1 draw), ${count('single')} single pass, ${count('clipped')} clipped, ${count('culled')} culled` : 'octosort off: three sorts objects by centre, triangles in file order',
    ].join('\n');
  }
  requestAnimationFrame(frame);
}
void load(settings.scene);
requestAnimationFrame(frame);
(window as unknown as { octosortExample: { ready: () => boolean } }).octosortExample = { ready: () => handles.length > 0 || settings.mode !== 'octosort' };
