// WebGPU's types (navigator.gpu, GPUDevice, ...) are not in TypeScript's DOM lib yet; they come
// from @webgpu/types, for src/webgpu and whatever imports it. A user's app that type-checks
// against octosort/webgpu needs @webgpu/types too.
/// <reference types="@webgpu/types" />
