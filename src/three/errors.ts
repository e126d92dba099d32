/** Why a mesh cannot be drawn by octosort (thrown by `octosort()` / `new OctosortMesh()`, before anything changes). */
export class OctosortThreeError extends Error {
  constructor(message: string) {
    super(`octosort/three: ${message}`);
    this.name = 'OctosortThreeError';
  }
}
