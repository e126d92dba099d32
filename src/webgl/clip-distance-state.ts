/**
 * The CLIP_DISTANCE0..7 enables of each WebGL2 context as octosort last knew them, so that the
 * drawers can put the app's state back as found without asking the context every frame.
 *
 * Why a cache: CLIP_DISTANCEi_WEBGL are extension capabilities that Chrome's command-buffer
 * client does not mirror, so each `gl.isEnabled` on them is a synchronous round trip to the GPU
 * process, which waits for the queued work to finish. Asked every frame, the CPU time per frame
 * becomes the GPU time (measured in the demo on SwiftShader: 143 ms instead of 3 ms for
 * scope=scene). So each enable is asked once per context, at its first use, and from then on
 * follows the enables and disables that octosort itself makes (every octosort site goes
 * through this module).
 *
 * The assumption, documented on {@link clipDistanceStateChanged}: between octosort's draws the
 * app does not change these enables without telling octosort. Bits are indexed by
 * `enum - CLIP_DISTANCE0` (the extension's enums are consecutive, 0x3000..0x3007).
 *
 * Context loss: every GL state is back to its default after `webglcontextrestored`, so a cached
 * bit could be wrong there. The cache of a context is dropped on its canvas's
 * `webglcontextlost` and `webglcontextrestored` events, nothing is cached while the context is
 * lost, and the drawers' `restore()` drops it too (an app that restores before the events reach
 * this module's listeners).
 */

/** GL_CLIP_DISTANCE0 (= WEBGL_clip_cull_distance's CLIP_DISTANCE0_WEBGL); the other 7 follow it. */
const CLIP_DISTANCE0 = 0x3000;
const CLIP_DISTANCES = 8;

interface ClipBits {
  /** Bit i set: the enable of CLIP_DISTANCE0 + i is known (asked once, or set by octosort). */
  known: number;
  /** Bit i set: CLIP_DISTANCE0 + i is on (meaningful where known). */
  on: number;
}

const states = new WeakMap<WebGL2RenderingContext, ClipBits>();
const watched = new WeakSet<WebGL2RenderingContext>();

/** Bit mask of `count` clip distances from enum `first`, checked to lie within CLIP_DISTANCE0..7. */
function maskOf(first: number, count: number): number {
  const i = first - CLIP_DISTANCE0;
  if (!Number.isInteger(i) || !Number.isInteger(count) || i < 0 || count < 1 || i + count > CLIP_DISTANCES) {
    throw new Error(`octosort: clip distances ${first}+${count} are not within CLIP_DISTANCE0..7 (0x3000..0x3007)`);
  }
  return ((1 << count) - 1) << i;
}

function watchContextLoss(gl: WebGL2RenderingContext): void {
  if (watched.has(gl)) return;
  watched.add(gl);
  const canvas = gl.canvas as Partial<EventTarget> | null;
  if (typeof canvas?.addEventListener !== 'function') return;
  const forget = () => states.delete(gl);
  canvas.addEventListener('webglcontextlost', forget);
  canvas.addEventListener('webglcontextrestored', forget);
}

/** The context's cached bits, with the `mask` bits known (asked now where not); null while the context is lost. */
function stateOf(gl: WebGL2RenderingContext, mask: number): ClipBits | null {
  // A lost context answers isEnabled with false whatever the state will be after the restore.
  if (gl.isContextLost()) {
    states.delete(gl);
    return null;
  }
  let s = states.get(gl);
  if (!s) {
    s = { known: 0, on: 0 };
    states.set(gl, s);
    watchContextLoss(gl);
  }
  const unknown = mask & ~s.known;
  if (unknown) {
    for (let i = 0; i < CLIP_DISTANCES; i++) {
      const bit = 1 << i;
      // The one synchronous query per enable and context (see the module comment).
      if (unknown & bit && gl.isEnabled(CLIP_DISTANCE0 + i)) s.on |= bit;
    }
    s.known |= unknown;
  }
  return s;
}

/**
 * Turns on clip distances `first` .. `first + count - 1` (GL enums) for octosort's draws and
 * returns which of them were on before (bit k for `first + k`), as last known, to hand to
 * {@link restoreClipDistances}. Every one is enabled, also one believed on: octosort's own draw
 * is right even where the app changed an enable without telling (only the state put back can
 * then be wrong).
 */
export function enableClipDistances(gl: WebGL2RenderingContext, first: number, count: number): number {
  const mask = maskOf(first, count);
  const s = stateOf(gl, mask);
  const shift = first - CLIP_DISTANCE0;
  const wasOn = s ? (s.on & mask) >>> shift : 0;
  for (let k = 0; k < count; k++) gl.enable(first + k);
  if (s) s.on |= mask;
  return wasOn;
}

/**
 * Puts clip distances `first` .. `first + count - 1` back as `wasOn` (what
 * {@link enableClipDistances} returned): those that were off are disabled again.
 */
export function restoreClipDistances(gl: WebGL2RenderingContext, first: number, count: number, wasOn: number): void {
  const mask = maskOf(first, count);
  for (let k = 0; k < count; k++) if (!(wasOn & (1 << k))) gl.disable(first + k);
  const s = gl.isContextLost() ? null : states.get(gl);
  if (s) {
    const shift = first - CLIP_DISTANCE0;
    s.on = (s.on & ~mask) | ((wasOn << shift) & mask);
    s.known |= mask;
  }
}

/**
 * Tells octosort that the app changed `gl.enable` / `gl.disable` of CLIP_DISTANCE0..7_WEBGL
 * (WEBGL_clip_cull_distance) on this context since octosort's last draw on it.
 *
 * octosort's WebGL drawers ({@link OctosortDrawer}'s clipped passes, {@link SceneDrawer}'s
 * clipped cells and pieceClip, and octosort/three's meshes) turn some of these enables on for
 * their draws and put each back as the app had it. They do not ask the context each frame: in
 * Chrome that query is a synchronous wait for the GPU, which made the CPU time per frame equal
 * the GPU time. Instead each enable is asked once per context and then follows octosort's own
 * changes. So an app that toggles these enables itself between octosort's draws must call
 * this after doing so (the next draw asks the context again, once).
 *
 * If it does not: octosort's draws are still right (it enables what it needs every time), but
 * what it puts back is what it last knew. An enable the app turned on is off again after
 * octosort's next draw, and one the app turned off that octosort believed on stays on.
 *
 * Not needed for three.js's WebGLRenderer (it never enables CLIP_DISTANCE* itself; a material
 * with `extensions.clipCullDistance` leaves the enables to the app, which then calls this), nor
 * after a context loss (the cache is dropped then).
 */
export function clipDistanceStateChanged(gl: WebGL2RenderingContext): void {
  states.delete(gl);
}
