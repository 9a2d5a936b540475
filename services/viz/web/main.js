// The vdr-viz page: connects to ws://<page host>/ with the Foxglove WebSocket protocol
// (subprotocol foxglove.websocket.v1), subscribes to every channel the server advertises, and
// shows them in the VR window (three.js: /scene entities placed by /tf) and the data window.
// The robot across the link is a translucent ghost of hand and object beside the VE's solid
// ones: /robot/scene entities (frames robot/<name>) placed by /robot/tf, as the robot's
// telemetry reaches the viewer, a round trip late; /robot/predictive fills the robot's card.
// When the server goes away the page shows "disconnected" and keeps trying to reconnect; a
// server with a new session id starts the page afresh.
//
// Stable hooks for tests and tools (kept compatible; tests/integration/viz_browser uses them):
//   #status          text "free" before the object was ever attached, "grasped" while it is
//                    attached to the palm, "released" after a detach (also data-state)
//   #segment         the grasp segment: idle|move|approach|grasp|translate|place|release
//   #parent-frame    the object's parent frame ("world", or the palm link while attached)
//   #attached        "yes" | "no": the object's attached flag
//   #grasp-sequence  the glove sample of the grasp state shown: #status, #segment,
//                    #parent-frame, #attached, the object's position and the conditions all come
//                    from that one /vdr/grasp_state message, and so does the object's pose in the
//                    3D view (its transforms in /tf are not used once a state has come)
//   #contact-links   links in contact (/vdr/contact_set links_in_contact), sorted, ", "-separated;
//                    empty when there is none
//   #connection      "connecting" | "connected" | "disconnected" (also data-state)
//   #frames          message frames received so far
//   window.vdrViewer
//     .linkColor(name)   "#rrggbb" of the material the link (scene entity id or frame) is
//                        rendered with, null when the scene has no such link
//     .connected         true while the WebSocket is open
//     .framesReceived    message data frames received, over every connection
//     .entityIds()       ids of the scene entities
//     .frameParent(name) parent frame of a /tf frame, null when unknown
//     .onFrame(listener) listener(topic, message, timestampNs) after each message data frame has
//                        been taken in (a /tf or /robot/tf is in the frame tree by then);
//                        timestampNs: the message time (BigInt, ns), vdr-viz's reception of
//                        the sample. Returns a function that removes the listener
//     .opacity(name)     opacity of the material the entity is drawn with (1: solid), null when
//                        the scene has no such entity; the ghost's are "robot/<link>"
//     .predictive()      the robot's card as shown: {roundTripMs, ackRoundTripMs (medians, ms,
//                        null before any), command, holding, ack, ackCounts, lastRejected,
//                        divergence: [{object, mm, deg, nowMm, nowDeg} as text]}
//     .graspState()      {sequence, status, parentFrame, attached, segment, objectParent}: what
//                        the page shows of the grasp, and the object's parent in the 3D view
//     .nearLinks()       hand links drawn as near contact (within the near distance, not in
//                        contact), sorted
//     .snapshot()        the 3D view as drawn now, a "data:image/png;base64,..." URL (null
//                        without WebGL)
//     .framePosition(name) {x, y, z} (m) of a /tf frame in the world, composed along its
//                        parent chain as drawn; null when the chain does not reach "world"
//     .channels()        topics subscribed on the current connection
//     .problems          recent problems (bad frames, models that did not load), newest last
//     .rendering         true when WebGL is drawing the 3D view
//     .glRenderer        the WebGL renderer's name (null without WebGL)
//     .renderStats       {frames, totalMs, maxMs}: frames drawn and the main thread's time in them

import { Matrix4, Vector3 } from 'three';

import { FoxgloveClient } from './foxglove_client.js';
import { IN_CONTACT_COLOR, NEAR_CONTACT_COLOR, NEAR_CONTACT_M, SceneView } from './scene_view.js';
import { DataPanel } from './data_panel.js';

const MAX_PROBLEMS = 50;

const connectionEl = document.getElementById('connection');
const framesEl = document.getElementById('frames');
const serverNameEl = document.getElementById('server-name');
const serverMessageEl = document.getElementById('server-message');
const viewErrorEl = document.getElementById('view-error');

const problems = [];
function problem(text) {
  problems.push(text);
  if (problems.length > MAX_PROBLEMS) problems.shift();
  console.warn(`[vdr-viz] ${text}`);
}

const view = new SceneView(document.getElementById('view'), { onProblem: problem });
if (view.rendererError) {
  viewErrorEl.hidden = false;
  viewErrorEl.textContent = `3D view not available (WebGL): ${view.rendererError}`;
}
document.getElementById('reset-view').addEventListener('click', () => view.resetView());
const panel = new DataPanel(document);

// The legend: the two contact colours are the page's own; the hand's are the model's, once the
// scene has come (the first fingertip and the palm).
document.getElementById('legend-contact').style.background = IN_CONTACT_COLOR;
document.getElementById('legend-near').style.background = NEAR_CONTACT_COLOR;
document.getElementById('legend-near-mm').textContent = String(NEAR_CONTACT_M * 1e3);
function updateLegend() {
  // A fingertip not in contact now (in contact it is drawn in the contact colour).
  const tip = view.entityIds().find((id) => id.endsWith('_tip') && view.kindOf(id) === 'hand' && view.baseColor(id) !== null);
  for (const [id, name] of [['legend-tip', tip], ['legend-hand', 'palm']]) {
    const colour = name ? view.baseColor(name) : null;
    if (colour) document.getElementById(id).style.background = colour;
  }
  // The ghost, once the robot's telemetry has come.
  const ghost = view.entityIds().find((id) => view.kindOf(id) === 'robot_hand' && view.baseColor(id) !== null);
  document.getElementById('legend-ghost-item').hidden = ghost === undefined;
  if (ghost !== undefined) {
    const swatch = document.getElementById('legend-ghost');
    swatch.style.background = view.baseColor(ghost);
    swatch.style.opacity = String(view.opacity(ghost));
  }
}

let sessionId = null; // of the server last connected to
const frameListeners = new Set(); // window.vdrViewer.onFrame

// The newest /vdr/grasp_state not shown yet. It is shown on the panel's timer, in one step with
// the object's pose in the 3D view, so that the view and the panel always show the same state.
let pendingState = null;
// Objects whose pose comes from /vdr/grasp_state: their transforms in /tf are left out.
const stateObjects = new Set();

function withoutStateObjects(message) {
  if (stateObjects.size === 0 || !Array.isArray(message?.transforms)) return message;
  return { ...message, transforms: message.transforms.filter((t) => !stateObjects.has(t?.child_frame_id)) };
}

function showState(state) {
  const t = state?.transform;
  if (t && typeof t.child_frame_id === 'string') {
    stateObjects.add(t.child_frame_id);
    view.applyFrameTransforms({ transforms: [t] });
  }
  panel.handle('/vdr/grasp_state', state, 0n);
}

function showConnection(state) {
  connectionEl.textContent = state;
  connectionEl.dataset.state = state;
}

const client = new FoxgloveClient({
  url: `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/`,
  reconnectDelayMs: 1000,
  onConnectionChange: (connected) => showConnection(connected ? 'connected' : 'disconnected'),
  onServerInfo: (info) => {
    serverNameEl.textContent = String(info.name ?? '?');
    if (sessionId !== null && info.sessionId !== sessionId) {
      view.clear();
      panel.reset();
      pendingState = null;
      stateObjects.clear();
    }
    sessionId = info.sessionId ?? null;
  },
  onStatus: (level, text) => {
    // Foxglove status levels: 0 info, 1 warning, 2 error.
    serverMessageEl.textContent = text;
    serverMessageEl.dataset.level = String(level);
    if (level >= 1) problem(`status ${level}: ${text}`);
  },
  onMessage: (channel, message, timestampNs) => {
    try {
      if (channel.topic === '/tf') view.applyFrameTransforms(withoutStateObjects(message));
      else if (channel.topic === '/scene' || channel.topic === '/robot/scene') view.applySceneUpdate(message);
      else if (channel.topic === '/robot/tf') view.applyFrameTransforms(message);
      else if (channel.topic === '/vdr/grasp_state') pendingState = message;
      else panel.handle(channel.topic, message, timestampNs);
    } catch (error) {
      problem(`${channel.topic}: ${error.message}`);
    }
    for (const listener of frameListeners) {
      try {
        listener(channel.topic, message, timestampNs);
      } catch (error) {
        problem(`frame listener: ${error.message}`);
      }
    }
  },
});

window.vdrViewer = {
  linkColor: (name) => view.linkColor(name),
  get connected() { return client.connected; },
  get framesReceived() { return client.framesReceived; },
  entityIds: () => view.entityIds(),
  frameParent: (name) => view.frames.parentOf(name),
  onFrame: (listener) => {
    frameListeners.add(listener);
    return () => frameListeners.delete(listener);
  },
  opacity: (name) => view.opacity(name),
  predictive: () => {
    const el = (id) => document.getElementById(id);
    const ms = (id) => (el(id).dataset.ms === undefined ? null : Number(el(id).dataset.ms));
    return {
      roundTripMs: ms('robot-rtt'),
      ackRoundTripMs: ms('robot-ack-rtt'),
      command: el('robot-command').textContent,
      holding: el('robot-holding').textContent,
      ack: el('robot-ack').textContent,
      ackCounts: el('robot-ack-counts').textContent,
      lastRejected: el('robot-last-rejected').textContent,
      divergence: [...el('divergence').tBodies[0].rows].map((r) => ({
        object: r.cells[0].textContent, mm: r.cells[1].textContent, deg: r.cells[2].textContent,
        nowMm: r.cells[3].textContent, nowDeg: r.cells[4].textContent,
      })),
    };
  },
  graspState: () => {
    const text = (id) => document.getElementById(id).textContent;
    const objectId = panel.state_?.object?.object_id;
    return {
      sequence: text('grasp-sequence'),
      status: text('status'),
      parentFrame: text('parent-frame'),
      attached: text('attached'),
      segment: text('segment'),
      objectParent: typeof objectId === 'string' ? view.frames.parentOf(objectId) : null,
    };
  },
  nearLinks: () => view.nearLinks(),
  snapshot: () => view.snapshot(),
  framePosition: (name) => {
    const T_world_frame = new Matrix4();
    if (!view.frames.worldMatrix(name, T_world_frame)) return null;
    const p = new Vector3().setFromMatrixPosition(T_world_frame);
    return { x: p.x, y: p.y, z: p.z };
  },
  channels: () => [...client.channels.values()].map((c) => c.topic),
  problems,
  get rendering() { return view.rendererError === null; },
  get glRenderer() { return view.glRenderer; },
  get renderStats() { return { ...view.renderStats }; },
};

// The 3D view draws with the display (requestAnimationFrame: slow when the GPU, or a software
// WebGL, is); the data window is written on a timer of its own, so that it stays current
// however slowly frames are drawn.
const PANEL_PERIOD_MS = 100;

function frame() {
  view.render();
  requestAnimationFrame(frame);
}

client.start();
requestAnimationFrame(frame);
setInterval(() => {
  if (pendingState !== null) {
    showState(pendingState);
    pendingState = null;
  }
  panel.draw();
  updateLegend();
  framesEl.textContent = String(client.framesReceived);
}, PANEL_PERIOD_MS);
