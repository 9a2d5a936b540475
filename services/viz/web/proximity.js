// "Near contact": a hand link that is not in contact but whose surface is within NEAR_CONTACT_M
// of an object's. The page works it out from what /scene and /tf give (the links' spheres, and
// their cylinders as a row of spheres along the axis; the objects' cubes, spheres and
// cylinders; placed at their frames); meshes and the links' boxes are not considered. Pure
// functions on plain numbers, no three.js.

export const NEAR_CONTACT_M = 0.02;

// Signed distance (m) from point p = {x, y, z}, given in a primitive's own frame, to its surface
// (negative inside). kind: 'cube' (size = full extents), 'sphere' (size.x = diameter),
// 'cylinder' (along z; size.x = diameter, size.z = length). null for anything else.
export function signedDistance(kind, size, p) {
  if (kind === 'sphere') return Math.hypot(p.x, p.y, p.z) - size.x / 2;
  if (kind === 'cube') {
    const q = [Math.abs(p.x) - size.x / 2, Math.abs(p.y) - size.y / 2, Math.abs(p.z) - size.z / 2];
    const outside = Math.hypot(...q.map((v) => Math.max(v, 0)));
    return outside + Math.min(Math.max(...q), 0);
  }
  if (kind === 'cylinder') {
    const radial = Math.hypot(p.x, p.y) - size.x / 2;
    const axial = Math.abs(p.z) - size.z / 2;
    const outside = Math.hypot(Math.max(radial, 0), Math.max(axial, 0));
    return outside + Math.min(Math.max(radial, axial), 0);
  }
  return null;
}

// Gap (m) between a sphere of radius r at point p (primitive frame) and the primitive: the
// surface distance minus r; <= 0 when they overlap. null for an unsupported primitive.
export function sphereGap(kind, size, p, r) {
  const d = signedDistance(kind, size, p);
  return d === null ? null : d - r;
}

// The contact state a hand link is drawn in: 'contact' when the server says it is in contact,
// 'near' when not but its gap to an object is at most NEAR_CONTACT_M, else 'none'. gap: the
// smallest gap found, null when none could be computed.
export function contactState(inContact, gap) {
  if (inContact) return 'contact';
  return gap !== null && gap <= NEAR_CONTACT_M ? 'near' : 'none';
}
