// The tree of named frames from /tf (foxglove.FrameTransforms): each child frame has one parent
// and the transform T_parent_child. A frame's pose in the display frame (`world`) is the
// product of the transforms along its parent chain, so an object whose parent is the palm
// link follows the palm. The newest transform of a child replaces the older one; messages that
// carry only some frames (hand links in one, the object in another) update only those.

import * as THREE from 'three';

// Longest parent chain followed; a longer one is taken for a cycle.
const MAX_CHAIN = 64;

export class FrameTree {
  constructor(rootFrame = 'world') {
    this.root = rootFrame;
    this.frames_ = new Map(); // child frame -> { parent, matrix: T_parent_child }
  }

  clear() {
    this.frames_.clear();
  }

  // transforms: foxglove.FrameTransform[]. Entries without both frame ids, or with non-finite
  // numbers, are skipped and counted in the return value.
  update(transforms) {
    let rejected = 0;
    for (const t of transforms ?? []) {
      const parent = t?.parent_frame_id;
      const child = t?.child_frame_id;
      const p = t?.translation ?? {};
      const q = t?.rotation ?? {};
      const values = [p.x ?? 0, p.y ?? 0, p.z ?? 0, q.x ?? 0, q.y ?? 0, q.z ?? 0, q.w ?? 1];
      if (typeof parent !== 'string' || typeof child !== 'string' || !parent || !child ||
          parent === child || !values.every(Number.isFinite)) {
        rejected += 1;
        continue;
      }
      const quaternion = new THREE.Quaternion(values[3], values[4], values[5], values[6]);
      if (quaternion.lengthSq() < 1e-12) {
        rejected += 1;
        continue;
      }
      quaternion.normalize();
      const matrix = new THREE.Matrix4().compose(
        new THREE.Vector3(values[0], values[1], values[2]), quaternion, new THREE.Vector3(1, 1, 1));
      this.frames_.set(child, { parent, matrix });
    }
    return rejected;
  }

  parentOf(frame) {
    return this.frames_.get(frame)?.parent ?? null;
  }

  has(frame) {
    return frame === this.root || this.frames_.has(frame);
  }

  // Writes T_root_frame into `out` and returns true, or returns false when the frame's chain
  // does not reach the root (a frame not yet received, or a cycle).
  worldMatrix(frame, out) {
    out.identity();
    let current = frame;
    for (let depth = 0; depth < MAX_CHAIN; ++depth) {
      if (current === this.root) return true;
      const entry = this.frames_.get(current);
      if (!entry) return false;
      out.premultiply(entry.matrix);
      current = entry.parent;
    }
    return false;
  }
}
