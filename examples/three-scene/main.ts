// octosort/three scene-scope example: the built-in assembly (a transparent sponge housing with
// a sphere inside it, the teapot pushed through the sphere, the bunny sunk into it) as a
// THREE.Group of 4 meshes, each with its own colour, drawn as ONE scene-scale octosort object
// (octosortScene), per mesh with octosort(mesh) (three orders the meshes by their centres), or
// by three alone. Zoom into the housing to see the per-mesh order fail. Served by `npm start`
// at /examples/three-scene/ (?mode=scene|mesh|three&inside=1&rotate=0 for links and screenshots).
import GUI from 'lil-gui';
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { loadScene } from '../../src/io/scenes';
import { octosort, octosortScene, type OctosortMesh, type OctosortScene } from '../../src/three/index';

type Mode = 'octosort scene' | 'octosort per mesh' | 'three DoubleSide';
const query = new URLSearchParams(location.search);
const settings = {
  mode: ({ mesh: 'octosort per mesh', three: 'three DoubleSide' } as Record<string, Mode>)[query.get('mode') ?? ''] ?? ('octosort scene' as Mode),
  opacity: 0.4,
  autoRotate: query.get('rotate') !== '0',
  lit: true,
};

const canvas = document.getElementById('view') as HTMLCanvasElement;
const statsEl = document.getElementById('stats')!;
const noticeEl = document.getElementById('notice')!;
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
renderer.setPixelRatio(Math.min(devicePixelRatio, 2));
renderer.setClearColor(0x15171c);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
camera.position.set(1.7, 1.1, 3.2);
if (query.get('inside') === '1') camera.position.set(0.25, 0.2, 0.55);
const controls = new OrbitControls(camera, canvas);
controls.enableDamping = true;

const group = new THREE.Group();
group.name = 'assembly';
scene.add(group);
const COLOURS = [0x4fa3ff, 0xff7a45, 0x7ddc6a, 0xe0c341];
let meshes: THREE.Mesh[] = [];
let sceneHandle: OctosortScene | null = null;
let meshHandles: OctosortMesh[] = [];
let status = '';
let generation = 0;

function notice(text: string | null): void {
  noticeEl.hidden = !text;
  noticeEl.textContent = text ?? '';
}

/**
 * The scene's own material (a GLSL3 ShaderMaterial, optional): each mesh's colour and opacity
 * (octosortColor[] by object id) with a head-light term from the mesh's model-space normal
 * turned by its model-view (octosortModelView[]): what the default material leaves out.
 */
function litSceneMaterial(): THREE.ShaderMaterial {
  return new THREE.ShaderMaterial({
    glslVersion: THREE.GLSL3,
    vertexShader: `out vec3 vNormal;
void main() {
  vNormal = mat3(octosortModelView[octosortObjectIndex()]) * normal;
  gl_Position = octosortClipPosition();
}`,
    fragmentShader: `in vec3 vNormal;
out highp vec4 fragColor;
void main() {
  vec4 c = octosortColor[octosortObjectId];
  float light = 0.45 + 0.55 * abs(normalize(vNormal).z);
  fragColor = vec4(c.rgb * light, c.a);
  fragColor = linearToOutputTexel(fragColor);
}`,
    transparent: true, depthWrite: false, side: THREE.DoubleSide, forceSinglePass: true,
  });
}

async function build(): Promise<void> {
  const s = await loadScene('assembly');
  const scale = new THREE.Matrix4().makeScale(1.5 / s.radius, 1.5 / s.radius, 1.5 / s.radius);
  meshes = s.objects.map((o, i) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(o.model.mesh.positions, 3));
    g.setAttribute('normal', new THREE.BufferAttribute(o.model.mesh.normals, 3));
    g.setIndex(new THREE.BufferAttribute(o.model.mesh.indices, 1));
    const mesh = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: COLOURS[i % COLOURS.length], transparent: true, opacity: settings.opacity, depthWrite: false, side: THREE.DoubleSide }));
    mesh.name = o.name;
    mesh.matrixAutoUpdate = false;
    mesh.matrix.fromArray(o.modelMatrix).premultiply(scale);
    group.add(mesh);
    return mesh;
  });
  await applyMode();
}

async function applyMode(): Promise<void> {
  const g = ++generation;
  sceneHandle?.dispose();
  sceneHandle = null;
  for (const h of meshHandles) h.dispose();
  meshHandles = [];
  notice(null);
  try {
    if (settings.mode === 'octosort scene') {
      status = 'building the scene tree in a worker…';
      const h = await octosortScene(group, {
        ...(settings.lit ? { material: litSceneMaterial() } : {}),
        onProgress: (stage, f) => (status = `building the scene tree in a worker: ${stage} ${(100 * f).toFixed(0)}%`),
      });
      if (g !== generation) return h.dispose();
      sceneHandle = h;
      const r = h.sceneTree!.report;
      status = `scene tree: ${r.cells} cells, ${r.triangles.toLocaleString('en-US')} triangles after cuts (from ${r.sourceTriangles.toLocaleString('en-US')}), built in ${(r.ms / 1000).toFixed(1)} s`;
    } else if (settings.mode === 'octosort per mesh') {
      status = 'building per-mesh orders…';
      const made = await Promise.all(meshes.map((m) => octosort(m)));
      if (g !== generation) return made.forEach((h) => h.dispose());
      meshHandles = made;
      status = 'octosort per mesh: exact within each mesh, meshes ordered by three (by centre)';
    } else {
      status = 'three alone: meshes by centre, triangles in file order (DoubleSide: back faces, then front faces)';
    }
  } catch (e) {
    status = '';
    notice(`octosort could not draw the group: ${(e as Error).message}`);
  }
}

const gui = new GUI({ title: 'octosort scene + three.js' });
gui.add(settings, 'mode', ['octosort scene', 'octosort per mesh', 'three DoubleSide']).name('transparency').onChange(() => void applyMode());
gui.add(settings, 'lit').name('scene: own lit material').onChange(() => settings.mode === 'octosort scene' && void applyMode());
gui.add(settings, 'opacity', 0.05, 1, 0.01).onChange((v: number) => meshes.forEach((m) => ((m.material as THREE.Material).opacity = v)));
gui.add(settings, 'autoRotate').name('auto rotate');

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
  cpuMs += (t1 - t0 - cpuMs) * 0.05;
  frameMs += (now - last - frameMs) * 0.05;
  last = now;
  if (now - shown > 250) {
    shown = now;
    const info = renderer.info, f = sceneHandle?.frame;
    statsEl.textContent = [
      settings.mode,
      status,
      `frame ${frameMs.toFixed(1)} ms (display-capped), render() CPU ${cpuMs.toFixed(2)} ms`,
      `calls ${info.render.calls}, triangles ${info.render.triangles}, programs ${info.programs?.length ?? 0}`,
      f ? `cells drawn ${f.cellsDrawn}, clipped (camera's cell) ${f.clippedCells}, octosort draw calls ${f.calls}` : '',
    ].filter(Boolean).join('\n');
  }
  requestAnimationFrame(frame);
}
void build();
requestAnimationFrame(frame);
(window as unknown as { octosortExample: { ready: () => boolean } }).octosortExample = { ready: () => sceneHandle !== null || meshHandles.length > 0 || settings.mode === 'three DoubleSide' };
