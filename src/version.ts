/** The package version (semantic versioning; kept equal to packages/octosort/package.json by a test). */
export const VERSION = '0.2.0';
