// The VR window (the paper's Fig. 9, left): the hand links, the object and the table as the
// server describes them on /scene (foxglove.SceneUpdate), each entity placed at its frame from
// /tf (FrameTree). The scene graph is kept even when WebGL is not available, so the colours and
// poses stay inspectable; only drawing needs a renderer.
//
// Foxglove primitives: cubes and spheres have `size` = full extents (m); cylinders run along
// their pose's z with `size` = (diameter x, diameter y, height) and bottom/top scales; models
// are meshes at `url` (media_type model/stl, model/obj, model/vnd.collada+xml,
// model/gltf-binary, model/gltf+json) or inline base64 `data`.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { STLLoader } from 'three/addons/loaders/STLLoader.js';

import { FrameTree } from './frame_tree.js';
import { NEAR_CONTACT_M, contactState, sphereGap } from './proximity.js';

// Hand links near contact (proximity.js): a light yellow, far in hue and lightness from the
// red that the server gives links in contact, and from the hand's own grey and blue.
export const NEAR_CONTACT_COLOR = '#ffe14d';
export const IN_CONTACT_COLOR = '#ff0000'; // {1, 0, 0, 1} on /scene (docs/viz.md)
export { NEAR_CONTACT_M };
// Spheres along a hand link's cylinder (a phalanx) for the near-contact test.
const PROBES_PER_CYLINDER = 5;

const UNIT_BOX = new THREE.BoxGeometry(1, 1, 1);
const UNIT_SPHERE = new THREE.SphereGeometry(0.5, 32, 16);
const EMPTY_GEOMETRY = new THREE.BufferGeometry();
// three.js cylinders run along y; Foxglove's along z.
const Y_TO_Z = new THREE.Matrix4().makeRotationX(Math.PI / 2);

// The camera's start, z up: from +x, a little -y and above, looking along the plane of the
// section 7.2 side grasp's contacts (x = 0), so that the index and middle tips (-y side of the
// cylinder) and the thumb tip (+y side) are all in view, and the carry along +x stays in view.
const CAMERA_START = new THREE.Vector3(0.53, -0.24, 0.40);
const TARGET_START = new THREE.Vector3(-0.01, 0.03, 0.07);
const FIELD_OF_VIEW_DEG = 32;
// Frames drawn per second at most: a software WebGL (SwiftShader, llvmpipe: no GPU) draws on
// the CPU that the page's data handling and the services share.
const MAX_FPS_GPU = 60;
const MAX_FPS_SOFTWARE = 5;

function finite(value, fallback) {
  return Number.isFinite(value) ? value : fallback;
}

function poseMatrix(pose) {
  const p = pose?.position ?? {};
  const q = pose?.orientation ?? {};
  const quaternion = new THREE.Quaternion(finite(q.x, 0), finite(q.y, 0), finite(q.z, 0), finite(q.w, 1));
  if (quaternion.lengthSq() < 1e-12) quaternion.identity();
  quaternion.normalize();
  return new THREE.Matrix4().compose(
    new THREE.Vector3(finite(p.x, 0), finite(p.y, 0), finite(p.z, 0)), quaternion, new THREE.Vector3(1, 1, 1));
}

function vector(v, fallback) {
  return new THREE.Vector3(finite(v?.x, fallback), finite(v?.y, fallback), finite(v?.z, fallback));
}

// Foxglove colours are sRGB components in 0..1.
function makeMaterial(color) {
  const material = new THREE.MeshStandardMaterial({ roughness: 0.6, metalness: 0.05 });
  material.color.setRGB(finite(color?.r, 0.7), finite(color?.g, 0.7), finite(color?.b, 0.7), THREE.SRGBColorSpace);
  const alpha = finite(color?.a, 1);
  if (alpha < 1) {
    material.transparent = true;
    material.opacity = Math.max(0, alpha);
    material.depthWrite = false;
  }
  return material;
}

// Unit cylinders (diameter 1 at scale 1, height 1, along z) by their end scales, shared by
// every entity.
const cylinderGeometries = new Map();
function cylinderGeometry(bottomScale, topScale) {
  const key = `${bottomScale}/${topScale}`;
  let geometry = cylinderGeometries.get(key);
  if (!geometry) {
    geometry = new THREE.CylinderGeometry(0.5 * topScale, 0.5 * bottomScale, 1, 32, 1);
    geometry.applyMatrix4(Y_TO_Z);
    cylinderGeometries.set(key, geometry);
  }
  return geometry;
}

function base64ToArrayBuffer(text) {
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes.buffer;
}

function mediaTypeOf(model) {
  if (model.media_type) return model.media_type;
  const url = String(model.url ?? '').toLowerCase();
  if (url.endsWith('.stl')) return 'model/stl';
  if (url.endsWith('.obj')) return 'model/obj';
  if (url.endsWith('.dae')) return 'model/vnd.collada+xml';
  if (url.endsWith('.glb')) return 'model/gltf-binary';
  if (url.endsWith('.gltf')) return 'model/gltf+json';
  return '';
}

// The WebGL renderer's name, from a probe context; null without WebGL.
function webGlRendererName() {
  const gl = document.createElement('canvas').getContext('webgl2');
  if (!gl) return null;
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return name;
}

// WebGL without a GPU (SwiftShader, llvmpipe): every frame is drawn by the CPU.
function softwareWebGl() {
  return /swiftshader|llvmpipe|softpipe|software/i.test(webGlRendererName() ?? '');
}

export class SceneView {
  // container: the element the canvas fills. onProblem(text): a model that cannot be loaded,
  // an entity that cannot be shown.
  constructor(container, { onProblem = () => {} } = {}) {
    this.container_ = container;
    this.onProblem_ = onProblem;
    this.frames = new FrameTree('world');
    this.scene_ = new THREE.Scene();
    this.scene_.background = new THREE.Color(0xeef1f5);
    // entity id -> { entity (as received), group (placed at its frame), meshes (drawn, in
    // primitive order), materials (made for it), expiresAtMs }
    this.entities_ = new Map();
    this.meshCache_ = new Map(); // url (or inline key) -> Promise<THREE.Object3D template>
    this.renderer_ = null;       // null when WebGL is not available
    this.rendererError = null;   // why there is no renderer
    this.glRenderer = null;      // the WebGL renderer's name, when there is one
    this.softwareGl = false;     // WebGL without a GPU: fewer frames
    this.lastRenderMs_ = -Infinity;
    this.renderStats = { frames: 0, totalMs: 0, maxMs: 0 }; // of the renderer's draw calls (CPU)
    this.scratch_ = new THREE.Matrix4();
    // Set by anything that changes the picture (frames, entities, a loaded mesh, the camera, the
    // size): render() draws only then, so an idle page costs no GPU (or software GL) time.
    this.dirty_ = true;

    this.scene_.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
    // The sun casts shadows: they show how high above the table the hand and a lifted object are.
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(0.25, -0.35, 1.0);
    sun.castShadow = true;
    sun.shadow.mapSize.set(1024, 1024);
    sun.shadow.bias = -0.0005;
    Object.assign(sun.shadow.camera, { left: -0.4, right: 0.4, top: 0.4, bottom: -0.4, near: 0.1, far: 3 });
    this.scene_.add(sun);
    const fill = new THREE.DirectionalLight(0xffffff, 0.6);
    fill.position.set(-0.8, 0.6, 0.4);
    this.scene_.add(fill);
    const axes = new THREE.AxesHelper(0.05);
    axes.name = 'world axes';
    this.scene_.add(axes);

    this.camera_ = new THREE.PerspectiveCamera(FIELD_OF_VIEW_DEG, 1, 0.005, 20);
    this.camera_.up.set(0, 0, 1);
    this.camera_.position.copy(CAMERA_START);

    try {
      // Multisampling is the dearest part of a frame in software WebGL: off there.
      this.renderer_ = new THREE.WebGLRenderer({ antialias: !softwareWebGl() });
      this.renderer_.setPixelRatio(window.devicePixelRatio || 1);
      this.renderer_.shadowMap.enabled = true;
      this.renderer_.shadowMap.type = THREE.PCFShadowMap;
      container.appendChild(this.renderer_.domElement);
      this.controls_ = new OrbitControls(this.camera_, this.renderer_.domElement);
      this.controls_.target.copy(TARGET_START);
      this.controls_.update();
      this.controls_.addEventListener('change', () => { this.dirty_ = true; });
      new ResizeObserver(() => this.resize_()).observe(container);
      this.resize_();
      const gl = this.renderer_.getContext();
      const info = gl.getExtension('WEBGL_debug_renderer_info');
      this.glRenderer = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
      this.softwareGl = /swiftshader|llvmpipe|softpipe|software/i.test(this.glRenderer);
      console.info(`[vdr-viz] WebGL: ${this.glRenderer}${this.softwareGl ? ' (software: no multisampling, at most ' +
        `${MAX_FPS_SOFTWARE} frames/s)` : ''}`);
    } catch (error) {
      this.renderer_ = null;
      this.rendererError = error.message || String(error);
      this.camera_.lookAt(TARGET_START);
    }
  }

  resetView() {
    this.camera_.position.copy(CAMERA_START);
    this.controls_?.target.copy(TARGET_START);
    this.controls_?.update();
    this.dirty_ = true;
  }

  resize_() {
    const width = Math.max(1, this.container_.clientWidth);
    const height = Math.max(1, this.container_.clientHeight);
    this.camera_.aspect = width / height;
    this.camera_.updateProjectionMatrix();
    this.renderer_?.setSize(width, height, true);
    this.dirty_ = true;
  }

  // Forgets every entity and frame (a new server session).
  clear() {
    for (const id of [...this.entities_.keys()]) this.removeEntity_(id);
    this.frames.clear();
    this.dirty_ = true;
  }

  applyFrameTransforms(message) {
    this.dirty_ = true;
    const rejected = this.frames.update(message?.transforms);
    if (rejected > 0) this.onProblem_(`/tf: ${rejected} transform(s) without frame ids or with non-finite values skipped`);
  }

  applySceneUpdate(message) {
    this.dirty_ = true;
    for (const deletion of message?.deletions ?? []) {
      // type 0: MATCHING_ID, 1: ALL.
      if (deletion.type === 1) {
        for (const id of [...this.entities_.keys()]) this.removeEntity_(id);
      } else if (typeof deletion.id === 'string') {
        this.removeEntity_(deletion.id);
      }
    }
    for (const entity of message?.entities ?? []) {
      if (typeof entity?.id !== 'string' || typeof entity?.frame_id !== 'string') {
        this.onProblem_('/scene: entity without id or frame_id skipped');
        continue;
      }
      this.addEntity_(entity);
    }
  }

  removeEntity_(id) {
    const record = this.entities_.get(id);
    if (!record) return;
    this.scene_.remove(record.group);
    for (const material of record.materials) material.dispose();
    this.entities_.delete(id);
  }

  addEntity_(entity) {
    // A link near contact stays so when /scene sends it again (the set in contact changed
    // elsewhere): no flicker until the next frame is drawn.
    const wasNear = this.entities_.get(entity.id)?.near === true;
    this.removeEntity_(entity.id);
    const group = new THREE.Group();
    group.name = entity.id;
    group.matrixAutoUpdate = false;
    group.visible = false; // until its frame is known
    const meshes = [];
    const materials = []; // made here, disposed with the entity (loaded files' own are shared)
    const addPrimitive = (geometry, primitive, scale) => {
      const mesh = new THREE.Mesh(geometry, makeMaterial(primitive.color));
      // A see-through body (the robot's ghost) casts no shadow of a solid one.
      mesh.castShadow = !mesh.material.transparent;
      mesh.receiveShadow = true;
      materials.push(mesh.material);
      mesh.matrixAutoUpdate = false;
      mesh.matrix.copy(poseMatrix(primitive.pose)).scale(scale);
      group.add(mesh);
      meshes.push(mesh);
    };
    for (const cube of entity.cubes ?? []) addPrimitive(UNIT_BOX, cube, vector(cube.size, 0.01));
    for (const sphere of entity.spheres ?? []) addPrimitive(UNIT_SPHERE, sphere, vector(sphere.size, 0.01));
    for (const cylinder of entity.cylinders ?? []) {
      const geometry = cylinderGeometry(finite(cylinder.bottom_scale, 1), finite(cylinder.top_scale, 1));
      addPrimitive(geometry, cylinder, vector(cylinder.size, 0.01));
    }
    for (const model of entity.models ?? []) this.addModel_(entity, model, group, meshes, materials);

    const lifetimeMs = finite(entity.lifetime?.sec, 0) * 1e3 + finite(entity.lifetime?.nsec, 0) * 1e-6;
    const meta = Object.fromEntries((entity.metadata ?? []).map((kv) => [kv?.key, kv?.value]));
    // Shapes for the near-contact test, in the entity's frame: an object's primitives, and the
    // spheres a hand link is made of (a sphere; a cylinder as PROBES_PER_CYLINDER spheres of
    // its radius along its axis).
    const shapes = [];
    const probes = [];
    for (const kind of ['cube', 'sphere', 'cylinder']) {
      for (const primitive of entity[`${kind}s`] ?? []) {
        const size = vector(primitive.size, 0.01);
        const pose = poseMatrix(primitive.pose);
        shapes.push({ kind, size, pose });
        if (kind === 'sphere') probes.push({ centre: new THREE.Vector3().setFromMatrixPosition(pose), r: size.x / 2 });
        if (kind === 'cylinder') {
          for (let i = 0; i < PROBES_PER_CYLINDER; ++i) {
            const z = size.z * (i / (PROBES_PER_CYLINDER - 1) - 0.5);
            probes.push({ centre: new THREE.Vector3(0, 0, z).applyMatrix4(pose), r: size.x / 2 });
          }
        }
      }
    }
    this.entities_.set(entity.id, {
      entity, group, meshes, materials, shapes, probes,
      kind: meta.kind ?? '',
      inContact: meta.in_contact === 'true',
      baseColors: meshes.map((m) => m.material.color.clone()),
      near: false,
      expiresAtMs: lifetimeMs > 0 ? performance.now() + lifetimeMs : Infinity,
    });
    const record = this.entities_.get(entity.id);
    if (wasNear && record.kind === 'hand' && !record.inContact) {
      record.near = true;
      for (const mesh of meshes) mesh.material.color.set(NEAR_CONTACT_COLOR);
    }
    this.scene_.add(group);
  }

  // A mesh entry: the material (with the entry's colour) exists at once, so colours are known
  // while the file loads; the geometry comes when it has loaded.
  addModel_(entity, model, group, meshes, materials) {
    const mediaType = mediaTypeOf(model);
    const holder = new THREE.Group();
    holder.matrixAutoUpdate = false;
    holder.matrix.copy(poseMatrix(model.pose)).scale(vector(model.scale, 1));
    group.add(holder);
    const material = makeMaterial(model.color);
    materials.push(material);
    // A stand-in mesh keeps the material findable (linkColor) until the file has loaded.
    const standIn = new THREE.Mesh(EMPTY_GEOMETRY, material);
    holder.add(standIn);
    meshes.push(standIn);
    const key = model.url ? model.url : `inline:${entity.id}:${meshes.length}`;
    let template = this.meshCache_.get(key);
    if (!template) {
      template = this.loadModel_(model, mediaType);
      this.meshCache_.set(key, template);
      template.catch(() => this.meshCache_.delete(key));
    }
    // STL has no colours of its own; for other formats the entry's colour wins only with
    // override_color (Foxglove's rule).
    const entryColour = model.override_color || mediaType === 'model/stl';
    template.then((object) => {
      const copy = object.clone(true);
      let first = null;
      copy.traverse((node) => {
        if (!node.isMesh) return;
        if (entryColour || !node.material) node.material = material;
        node.castShadow = !node.material.transparent;
        node.receiveShadow = true;
        first ??= node;
      });
      holder.add(copy);
      holder.remove(standIn);
      this.dirty_ = true;
      // linkColor reads the material the mesh is drawn with.
      const i = meshes.indexOf(standIn);
      if (i >= 0 && first) meshes[i] = first;
    }).catch((error) => {
      this.onProblem_(`/scene: entity ${entity.id}: cannot load ${model.url || 'inline model'} (${mediaType || 'unknown media type'}): ${error.message}`);
    });
  }

  async loadModel_(model, mediaType) {
    const fetchBytes = async () => {
      if (model.url) {
        const response = await fetch(model.url);
        if (!response.ok) throw new Error(`HTTP ${response.status}`);
        return response.arrayBuffer();
      }
      if (typeof model.data === 'string' && model.data.length > 0) return base64ToArrayBuffer(model.data);
      throw new Error('neither url nor data');
    };
    const bytes = await fetchBytes();
    if (mediaType === 'model/stl') {
      const geometry = new STLLoader().parse(bytes);
      geometry.computeVertexNormals();
      return new THREE.Mesh(geometry);
    }
    if (mediaType === 'model/obj') {
      const { OBJLoader } = await import('three/addons/loaders/OBJLoader.js');
      return new OBJLoader().parse(new TextDecoder().decode(bytes));
    }
    if (mediaType === 'model/vnd.collada+xml') {
      const { ColladaLoader } = await import('three/addons/loaders/ColladaLoader.js');
      const base = model.url ? model.url.slice(0, model.url.lastIndexOf('/') + 1) : '';
      const collada = new ColladaLoader().parse(new TextDecoder().decode(bytes), base);
      // Coordinates are taken as written, in the link frame, as the collision library does
      // (docs/collision.md): the loader's turn of a Z_UP file to y-up is undone; its <unit>
      // scale is kept.
      collada.scene.rotation.set(0, 0, 0);
      return collada.scene;
    }
    if (mediaType === 'model/gltf-binary' || mediaType === 'model/gltf+json') {
      const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
      const base = model.url ? model.url.slice(0, model.url.lastIndexOf('/') + 1) : '';
      const gltf = await new GLTFLoader().parseAsync(bytes, base);
      return gltf.scene;
    }
    throw new Error(`unsupported media type "${mediaType}"`);
  }

  // "#rrggbb" of the material the link (entity id, else the entity on that frame) is drawn
  // with, or null when there is no such entity.
  linkColor(name) {
    let record = this.entities_.get(name);
    if (!record) {
      for (const r of this.entities_.values()) {
        if (r.entity.frame_id === name) {
          record = r;
          break;
        }
      }
    }
    const mesh = record?.meshes[0];
    return mesh ? `#${mesh.material.color.getHexString(THREE.SRGBColorSpace)}` : null;
  }

  entityIds() {
    return [...this.entities_.keys()];
  }

  // The entity's metadata kind (hand, object, support, robot_hand, robot_object), null when
  // there is no such entity.
  kindOf(name) {
    return this.entities_.get(name)?.kind ?? null;
  }

  // Opacity of the material the entity is drawn with (1: solid), null when there is no such
  // entity.
  opacity(name) {
    const mesh = this.entities_.get(name)?.meshes[0];
    if (!mesh) return null;
    return mesh.material.transparent ? mesh.material.opacity : 1;
  }

  // "#rrggbb" of the entity's own colour (its first primitive, from /scene) while it is not in
  // contact (in contact, /scene gives it the contact colour); null otherwise or when there is
  // no such entity.
  baseColor(name) {
    const record = this.entities_.get(name);
    const c = record && !record.inContact ? record.baseColors[0] : null;
    return c ? `#${c.getHexString(THREE.SRGBColorSpace)}` : null;
  }

  // The 3D view as a "data:image/png" URL (null without WebGL): placed, drawn and read in one
  // go, so the picture is the scene as it stands, near-contact colours included.
  snapshot() {
    if (!this.renderer_) return null;
    this.placeEntities_();
    this.renderer_.render(this.scene_, this.camera_);
    return this.renderer_.domElement.toDataURL('image/png');
  }

  // Hand links drawn as near contact, sorted.
  nearLinks() {
    return [...this.entities_].filter(([, r]) => r.near).map(([id]) => id).sort();
  }

  // Marks the hand links near contact and gives them NEAR_CONTACT_COLOR (their own colour
  // back when they are not). Needs the groups placed (render()).
  updateNearContact_() {
    const objects = [...this.entities_.values()].filter((r) => r.kind === 'object' && r.group.visible);
    const centre = new THREE.Vector3();
    const local = new THREE.Vector3();
    const toPrimitive = new THREE.Matrix4();
    for (const link of this.entities_.values()) {
      if (link.kind !== 'hand') continue;
      let gap = null;
      if (link.group.visible) {
        for (const probe of link.probes) {
          centre.copy(probe.centre).applyMatrix4(link.group.matrix);
          for (const object of objects) {
            for (const shape of object.shapes) {
              // world -> object primitive: (T_world_entity * T_entity_primitive)^-1
              toPrimitive.copy(object.group.matrix).multiply(shape.pose).invert();
              local.copy(centre).applyMatrix4(toPrimitive);
              const g = sphereGap(shape.kind, shape.size, local, probe.r);
              if (g !== null && (gap === null || g < gap)) gap = g;
            }
          }
        }
      }
      const near = contactState(link.inContact, gap) === 'near';
      if (near === link.near) continue;
      link.near = near;
      link.meshes.forEach((mesh, i) => {
        if (near) mesh.material.color.set(NEAR_CONTACT_COLOR);
        else mesh.material.color.copy(link.baseColors[i]);
      });
    }
  }

  // Each entity at its frame (hidden when its frame does not reach `world`), and the links near
  // contact marked.
  placeEntities_() {
    for (const record of this.entities_.values()) {
      const placed = this.frames.worldMatrix(record.entity.frame_id, this.scratch_);
      record.group.visible = placed;
      if (placed) {
        record.group.matrix.copy(this.scratch_);
        record.group.matrixWorldNeedsUpdate = true;
      }
    }
    this.updateNearContact_();
  }

  // Places every entity at its frame and draws. Entities whose frame does not reach `world`
  // are hidden.
  render() {
    const now = performance.now();
    for (const [id, record] of this.entities_) {
      if (now > record.expiresAtMs) {
        this.removeEntity_(id);
        this.dirty_ = true;
      }
    }
    if (!this.dirty_) return;
    if (now - this.lastRenderMs_ < 1000 / (this.softwareGl ? MAX_FPS_SOFTWARE : MAX_FPS_GPU) - 1) return;
    this.lastRenderMs_ = now;
    this.dirty_ = false;
    this.placeEntities_();
    if (this.renderer_) {
      const begin = performance.now();
      this.renderer_.render(this.scene_, this.camera_);
      const ms = performance.now() - begin;
      this.renderStats.frames += 1;
      this.renderStats.totalMs += ms;
      this.renderStats.maxMs = Math.max(this.renderStats.maxMs, ms);
    }
  }
}
