// Vite imports of shader sources and asset URLs.
declare module '*.glsl?raw' {
  const source: string;
  export default source;
}
declare module '*?url' {
  const url: string;
  export default url;
}
declare module '*.wgsl?raw' {
  const source: string;
  export default source;
}
