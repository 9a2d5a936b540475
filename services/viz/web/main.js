// The vdr-viz page: connects to ws://<page host>/ with the Foxglove WebSocket protocol
// (subprotocol foxglove.websocket.v1), subscribes to every channel the server advertises, and
// shows them in the VR window (three.js: /scene entities placed by /tf) and the data window.
// When the server goes away the page shows "disconnected" and keeps trying to reconnect; a
// server with a new session id starts the page afresh.
//
// Stable hooks for tests and tools (kept compatible; tests/integration/viz_browser uses them):
//   #status          text "free" before the object was ever attached, "grasped" while it is
//                    attached to the palm, "released" after a detach (also data-state)
//   #segment         the grasp segment: idle|move|approach|grasp|translate|place|release
//   #parent-frame    the object's parent frame ("world", or the palm link while attached)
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
//     .framePosition(name) {x, y, z} (m) of a /tf frame in the world, composed along its
//                        parent chain as drawn; null when the chain does not reach "world"
//     .channels()        topics subscribed on the current connection
//     .problems          recent problems (bad frames, models that did not load), newest last
//     .rendering         true when WebGL is drawing the 3D view
//     .glRenderer        the WebGL renderer's name (null without WebGL)
//     .renderStats       {frames, totalMs, maxMs}: frames drawn and the main thread's time in them

import { Matrix4, Vector3 } from 'three';

import { FoxgloveClient } from './foxglove_client.js';
import { SceneView } from './scene_view.js';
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

let sessionId = null; // of the server last connected to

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
      if (channel.topic === '/tf') view.applyFrameTransforms(message);
      else if (channel.topic === '/scene') view.applySceneUpdate(message);
      else panel.handle(channel.topic, message, timestampNs);
    } catch (error) {
      problem(`${channel.topic}: ${error.message}`);
    }
  },
});

window.vdrViewer = {
  linkColor: (name) => view.linkColor(name),
  get connected() { return client.connected; },
  get framesReceived() { return client.framesReceived; },
  entityIds: () => view.entityIds(),
  frameParent: (name) => view.frames.parentOf(name),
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
  panel.draw();
  framesEl.textContent = String(client.framesReceived);
}, PANEL_PERIOD_MS);
