// Helpers of the consumer test: pack the library as npm would publish it, and install the
// tarball into a fresh project outside this repository (so nothing resolves from the repo's
// own node_modules), offline, from the local npm cache.
import { execFileSync } from 'node:child_process';
import { cpSync, mkdirSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { buildLibrary } from '../../scripts/build-lib';
import { PROJECT_ROOT } from '../../cli/server';

export interface PackedFile {
  path: string;
  size: number;
}

export interface Packed {
  tarball: string;
  integrity: string;
  files: PackedFile[];
  size: number;
  unpackedSize: number;
}

const npm = (args: string[], cwd: string) => execFileSync('npm', args, { cwd, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });

/** Builds packages/octosort and packs it into `dir`. */
export async function packLibrary(dir: string): Promise<Packed> {
  await buildLibrary();
  const out = npm(['pack', resolve(PROJECT_ROOT, 'packages/octosort'), '--pack-destination', dir, '--json'], PROJECT_ROOT);
  const [info] = JSON.parse(out) as Array<{ filename: string; integrity: string; files: PackedFile[]; size: number; unpackedSize: number }>;
  return { tarball: join(dir, info.filename), integrity: info.integrity, files: info.files, size: info.size, unpackedSize: info.unpackedSize };
}

interface LockEntry {
  version: string;
  resolved?: string;
  integrity?: string;
  dependencies?: Record<string, string>;
  peerDependencies?: Record<string, string>;
  peerDependenciesMeta?: Record<string, { optional?: boolean }>;
  [key: string]: unknown;
}

/**
 * A fresh project in a temporary folder with the tarball and `dependencies` (names; at the
 * versions this repo's package-lock holds) installed by `npm ci --offline`. The project's
 * lockfile is made from the repo's: npm then takes every package from the cache by its
 * integrity and asks no registry. The octosort entry lists the dependencies the tarball's
 * package.json declares, so an undeclared one is simply absent from the project.
 */
export function consumerProject(packed: Packed, dependencies: readonly string[]): string {
  const dir = mkdtempSync(join(tmpdir(), 'octosort-consumer-'));
  const repoLock = JSON.parse(readFileSync(resolve(PROJECT_ROOT, 'package-lock.json'), 'utf8')) as { packages: Record<string, LockEntry> };
  const manifest = JSON.parse(readFileSync(resolve(PROJECT_ROOT, 'packages/octosort/package.json'), 'utf8')) as LockEntry & { license: string };
  const packages: Record<string, LockEntry> = {};
  // Node's resolution over the lockfile's paths: nearest node_modules first.
  const visit = (name: string, from: string) => {
    let base = from;
    for (;;) {
      const key = `${base ? `${base}/` : ''}node_modules/${name}`;
      const entry = repoLock.packages[key];
      if (entry) {
        if (packages[key]) return;
        const { dev: _dev, devOptional: _devOptional, peer: _peer, ...kept } = entry as LockEntry & { dev?: unknown; devOptional?: unknown; peer?: unknown };
        packages[key] = kept;
        for (const d of Object.keys(entry.dependencies ?? {})) visit(d, key);
        return;
      }
      if (!base) throw new Error(`consumer project: ${name} (needed by ${from || 'the project'}) is not in package-lock.json`);
      const cut = base.lastIndexOf('/node_modules/');
      base = cut < 0 ? '' : base.slice(0, cut);
    }
  };
  const versions: Record<string, string> = {};
  for (const d of dependencies) {
    visit(d, '');
    versions[d] = packages[`node_modules/${d}`].version;
  }
  for (const d of Object.keys(manifest.dependencies ?? {})) visit(d, '');
  packages['node_modules/octosort'] = {
    version: manifest.version,
    resolved: `file:${packed.tarball}`,
    integrity: packed.integrity,
    license: manifest.license,
    ...(manifest.dependencies ? { dependencies: manifest.dependencies } : {}),
    ...(manifest.peerDependencies ? { peerDependencies: manifest.peerDependencies } : {}),
    ...(manifest.peerDependenciesMeta ? { peerDependenciesMeta: manifest.peerDependenciesMeta } : {}),
  };
  const pkg = { name: 'octosort-consumer', version: '1.0.0', private: true, type: 'module', dependencies: { octosort: `file:${packed.tarball}`, ...versions } };
  writeFileSync(join(dir, 'package.json'), JSON.stringify(pkg, null, 2));
  const lock = { name: pkg.name, version: pkg.version, lockfileVersion: 3, requires: true, packages: { '': { name: pkg.name, version: pkg.version, dependencies: pkg.dependencies }, ...packages } };
  writeFileSync(join(dir, 'package-lock.json'), JSON.stringify(lock, null, 2));
  npm(['ci', '--offline', '--no-audit', '--no-fund', '--ignore-scripts', '--loglevel=error'], dir);
  return dir;
}

/** Copies a folder of the repo (e.g. examples/webgl) into the consumer project. */
export function copyIntoProject(dir: string, from: string, to: string): string {
  const target = join(dir, to);
  mkdirSync(target, { recursive: true });
  cpSync(resolve(PROJECT_ROOT, from), target, { recursive: true, filter: (p) => !p.endsWith('package.json') });
  return target;
}

/** Runs the repo's TypeScript compiler on a project's tsconfig; returns its output (throws on errors). */
export function typeCheck(dir: string): string {
  return execFileSync(process.execPath, [resolve(PROJECT_ROOT, 'node_modules/typescript/bin/tsc'), '-p', join(dir, 'tsconfig.json')], { cwd: dir, encoding: 'utf8' });
}
