// The data window (the paper's Fig. 9, right): joint angles, contact forces with their plot,
// the grasp segment and conditions (a)-(c), force closure, the object's parent frame, recent
// grasp events and the DDS topics' rates and latencies. Everything shown comes from the
// server's channels; text from the server is only ever set as textContent.
//
// The grasp facts (#status, #segment, #parent-frame, #attached, the object's position, the
// conditions) come from /vdr/grasp_state alone: one message holds the GraspStatus and the
// ObjectState of the same glove sample, and all of them are written from one message at once,
// so the page never shows a status with another sample's parent frame. #grasp-sequence names
// that sample. Events only add to the list (a 'detached' event marks the object as released
// once a state says it is no longer attached).
//
// The robot's card comes from /robot/predictive (vdr-viz's PredictiveDisplay): the round trip
// measured from the data (#robot-rtt, its median in ms also in data-ms), the last command the
// robot executed, the last acknowledgement and each object's divergence between the VE and
// the robot.

import { ForcePlot } from './force_plot.js';

const MAX_EVENTS = 30;
const RAD_TO_DEG = 180 / Math.PI;

function number(value, digits) {
  return Number.isFinite(value) ? value.toFixed(digits) : '–';
}

// value × factor, or '–' when value is not a number (null stays null, not 0).
function scaled(value, factor, digits) {
  return typeof value === 'number' ? number(value * factor, digits) : '–';
}

function yesNo(value) {
  return value === true ? 'yes' : value === false ? 'no' : '–';
}

function cell(row, text, className = '') {
  const td = document.createElement('td');
  td.textContent = text;
  if (className) td.className = className;
  row.appendChild(td);
  return td;
}

export class DataPanel {
  constructor(doc = document) {
    const $ = (id) => doc.getElementById(id);
    this.el_ = {
      status: $('status'), segment: $('segment'), object: $('object'), parentFrame: $('parent-frame'),
      objectPosition: $('object-position'), resting: $('resting'), stable: $('stable'), attached: $('attached'),
      forceClosure: $('force-closure'), epsilon: $('epsilon'), contactCount: $('contact-count'),
      contactLinks: $('contact-links'), forces: $('forces').tBodies[0], joints: $('joints').tBodies[0],
      clampedCount: $('clamped-count'), events: $('events'), topics: $('topics').tBodies[0],
    };
    this.conditions_ = {};
    for (const name of ['coplanar_axis', 'force_balance', 'friction_cone']) {
      const row = $(`cond-${name}`);
      this.conditions_[name] = { row, sat: row.querySelector('.sat'), margin: row.querySelector('.margin') };
    }
    this.el_.graspSequence = $('grasp-sequence');
    this.robot_ = {
      rtt: $('robot-rtt'), ackRtt: $('robot-ack-rtt'), command: $('robot-command'), holding: $('robot-holding'),
      ack: $('robot-ack'), ackCounts: $('robot-ack-counts'), lastRejected: $('robot-last-rejected'),
      divergence: $('divergence').tBodies[0],
    };
    this.plot = new ForcePlot($('force-plot'), { windowS: 10 });
    this.state_ = null;         // the /vdr/grasp_state shown, null before the first
    this.everAttached_ = false; // a state was attached, or a 'detached' event came, this session
    this.pending_ = new Map();   // topic -> newest message not yet written into the page
    this.jointRows_ = new Map(); // joint -> { row, deg, rad, clamped }
    this.topicRows_ = new Map(); // topic -> { received, rate, p50, last }
  }

  // A new server session: everything shown so far belongs to another run.
  reset() {
    this.state_ = null;
    this.everAttached_ = false;
    this.pending_.clear();
    this.plot.clear();
    for (const e of [this.el_.forces, this.el_.joints, this.el_.events, this.el_.topics]) e.replaceChildren();
    this.jointRows_.clear();
    this.topicRows_.clear();
    this.el_.contactLinks.textContent = '';
    this.robot_.divergence.replaceChildren();
    for (const key of ['rtt', 'ackRtt', 'command', 'holding', 'ack', 'ackCounts']) {
      this.robot_[key].textContent = '–';
      delete this.robot_[key].dataset.ms;
      delete this.robot_[key].dataset.status;
      delete this.robot_[key].dataset.holding;
    }
    this.robot_.lastRejected.textContent = 'none';
    for (const key of ['object', 'objectPosition', 'resting', 'stable', 'forceClosure', 'epsilon',
      'contactCount']) this.el_[key].textContent = '–';
    for (const c of Object.values(this.conditions_)) {
      c.sat.textContent = '–';
      c.margin.textContent = '–';
      delete c.row.dataset.satisfied;
    }
    this.showFacts_();
  }

  // The object's attached flag in the state shown (null before any state).
  attached() {
    const a = this.state_?.object?.attached;
    return typeof a === 'boolean' ? a : null;
  }

  // "grasped" while the state shown has the object attached to the palm, "released" once it
  // was attached (or detached) and no longer is, "free" before.
  statusText() {
    if (this.attached() === true) return 'grasped';
    return this.everAttached_ ? 'released' : 'free';
  }

  // #status, #attached, #segment, #parent-frame and #grasp-sequence, all from the state shown.
  showFacts_() {
    const text = this.statusText();
    const state = this.state_;
    const segment = typeof state?.status?.segment === 'string' ? state.status.segment : null;
    const parent = typeof state?.object?.parent_frame === 'string' && state.object.parent_frame
      ? state.object.parent_frame : null;
    this.el_.status.textContent = text;
    this.el_.status.dataset.state = text;
    this.el_.attached.textContent = yesNo(this.attached());
    this.el_.segment.textContent = segment ?? '–';
    this.el_.segment.dataset.segment = segment ?? '';
    this.el_.parentFrame.textContent = parent ?? '–';
    this.el_.graspSequence.textContent = Number.isFinite(state?.sequence) ? String(state.sequence) : '–';
  }

  // Takes one message; stampNs: BigInt message time. Events and the force history are taken in
  // at once; everything else is written by draw(), once per period, from the newest message of
  // each topic.
  handle(topic, message, stampNs) {
    switch (topic) {
      case '/vdr/grasp_state':
        break;
      case '/vdr/grasp_event':
        this.graspEvent_(message);
        return;
      case '/vdr/contact_forces':
        this.plot.add(Number(stampNs) * 1e-9, Array.isArray(message.forces) ? message.forces : []);
        break;
      case '/vdr/hand_state':
      case '/vdr/contact_set':
      case '/vdr/topic_stats':
      case '/robot/predictive':
        break;
      default:
        return;
    }
    this.pending_.set(topic, message);
  }

  // Writes what came since the last call into the page.
  draw() {
    for (const [topic, m] of this.pending_) {
      switch (topic) {
        case '/vdr/hand_state': this.handState_(m); break;
        case '/vdr/contact_set': this.contactSet_(m); break;
        case '/vdr/contact_forces': this.contactForces_(m); break;
        case '/vdr/grasp_state': this.graspState_(m); break;
        case '/vdr/topic_stats': this.topicStats_(m); break;
        case '/robot/predictive': this.predictive_(m); break;
        default: break;
      }
    }
    this.pending_.clear();
    this.plot.draw();
  }

  handState_(m) {
    for (const j of m.joints ?? []) {
      if (typeof j?.joint !== 'string') continue;
      let r = this.jointRows_.get(j.joint);
      if (!r) {
        const row = document.createElement('tr');
        cell(row, j.joint);
        r = { row, deg: cell(row, '', 'num'), rad: cell(row, '', 'num'), clamped: cell(row, '') };
        this.jointRows_.set(j.joint, r);
        this.el_.joints.appendChild(row);
      }
      r.deg.textContent = number(j.position_rad * RAD_TO_DEG, 1);
      r.rad.textContent = number(j.position_rad, 3);
      r.clamped.textContent = j.clamped ? 'clamped' : '';
      r.row.classList.toggle('clamped', j.clamped === true);
    }
    this.el_.clampedCount.textContent = Number.isFinite(m.clamped_count) && m.clamped_count > 0
      ? `${m.clamped_count} at a limit` : '';
  }

  contactSet_(m) {
    const links = Array.isArray(m.links_in_contact) ? m.links_in_contact.filter((l) => typeof l === 'string') : [];
    this.el_.contactLinks.textContent = [...links].sort().join(', ');
  }

  contactForces_(m) {
    const forces = Array.isArray(m.forces) ? m.forces : [];
    const body = this.el_.forces;
    // Rows are kept and rewritten: no new elements for every sample.
    while (body.rows.length > forces.length) body.deleteRow(-1);
    while (body.rows.length < forces.length) {
      const row = body.insertRow();
      for (let i = 0; i < 8; ++i) cell(row, '', i > 0 && i < 7 ? 'num' : '');
    }
    forces.forEach((f, i) => {
      const c = body.rows[i].cells;
      c[0].textContent = `${f.link ?? '?'}`;
      c[1].textContent = number(f.normal_force_n, 2);
      c[2].textContent = number(f.total_force_n, 2);
      c[3].textContent = number(f.theta_rad * RAD_TO_DEG, 1);
      c[4].textContent = number(f.x_m * 1e3, 2);
      c[5].textContent = number(f.xdot_mps * 1e3, 1);
      c[6].textContent = number(f.mu, 2);
      c[7].textContent = f.cone_satisfied === true ? 'inside' : f.cone_satisfied === false ? 'outside' : '–';
      if (typeof f.cone_satisfied === 'boolean') c[7].dataset.satisfied = String(f.cone_satisfied);
      else delete c[7].dataset.satisfied;
    });
  }

  // Every grasp fact from one state: its status half and its object half.
  graspState_(state) {
    this.state_ = state;
    if (state?.object?.attached === true) this.everAttached_ = true;
    this.graspStatus_(state.status ?? {});
    this.objectState_(state.object ?? {});
    this.showFacts_();
  }

  graspStatus_(m) {
    for (const [name, c] of Object.entries(this.conditions_)) {
      const condition = m[name] ?? {};
      c.sat.textContent = yesNo(condition.satisfied);
      c.margin.textContent = number(condition.margin, 4);
      if (typeof condition.satisfied === 'boolean') c.row.dataset.satisfied = String(condition.satisfied);
    }
    this.el_.object.textContent = typeof m.object === 'string' && m.object ? m.object : '–';
    this.el_.stable.textContent = yesNo(m.stable);
    this.el_.forceClosure.textContent = yesNo(m.force_closure);
    this.el_.epsilon.textContent = number(m.epsilon_quality, 4);
    this.el_.contactCount.textContent = Number.isFinite(m.contact_count) ? String(m.contact_count) : '–';
  }

  graspEvent_(m) {
    // A detach says the object was held: once the state shown is no longer attached, the
    // status reads "released" (an attach event changes nothing before its state arrives).
    if (m.kind === 'detached') this.everAttached_ = true;
    const item = document.createElement('li');
    item.dataset.kind = String(m.kind ?? '');
    const part = (text, className) => {
      const span = document.createElement('span');
      span.className = className;
      span.textContent = text;
      item.appendChild(span);
    };
    part(`#${m.sequence ?? '?'}`, 'seq');
    part(String(m.kind ?? '?'), 'kind');
    if (m.from_segment || m.to_segment) part(`${m.from_segment ?? '?'} → ${m.to_segment ?? '?'}`, 'segments');
    if (m.object) part(String(m.object), 'object');
    if (m.reason) {
      part(String(m.reason), 'reason');
      item.title = String(m.reason);
    }
    this.el_.events.prepend(item);
    while (this.el_.events.children.length > MAX_EVENTS) this.el_.events.lastElementChild.remove();
  }

  objectState_(m) {
    if (typeof m.object_id === 'string' && m.object_id) this.el_.object.textContent = m.object_id;
    const p = m.T_world_object?.position;
    if (p && [p.x, p.y, p.z].every(Number.isFinite)) {
      this.el_.objectPosition.textContent = `x ${(p.x * 1e3).toFixed(1)}, y ${(p.y * 1e3).toFixed(1)}, z ${(p.z * 1e3).toFixed(1)}`;
    }
    this.el_.resting.textContent = yesNo(m.resting);
  }

  predictive_(m) {
    const r = this.robot_;
    const roundTrip = (el, median, last) => {
      el.textContent = Number.isFinite(median) ? `${median.toFixed(1)} ms (last ${number(last, 1)})` : '–';
      if (Number.isFinite(median)) el.dataset.ms = String(median);
      else delete el.dataset.ms;
    };
    roundTrip(r.rtt, m.round_trip_ms_p50, m.round_trip_ms);
    roundTrip(r.ackRtt, m.ack_round_trip_ms_p50, m.ack_round_trip_ms);
    r.command.textContent = Number.isFinite(m.command_sequence) && m.command_sequence > 0 ? `#${m.command_sequence}` : '–';
    r.holding.textContent = yesNo(m.holding);
    r.holding.dataset.holding = String(m.holding === true);
    const ack = m.ack;
    if (ack && typeof ack === 'object') {
      const status = typeof ack.status === 'string' ? ack.status : '?';
      r.ack.textContent = `#${ack.command_sequence ?? '?'} ${status}${ack.reason ? `: ${ack.reason}` : ''}`;
      r.ack.dataset.status = status;
      r.ack.title = String(ack.reason ?? '');
      r.ackCounts.textContent = `${ack.accepted_count ?? '?'} / ${ack.rejected_count ?? '?'}`;
      r.lastRejected.textContent = Number.isFinite(ack.last_rejected_sequence) && ack.last_rejected_sequence > 0
        ? `#${ack.last_rejected_sequence}: ${ack.last_rejected_reason ?? ''}` : 'none';
    }
    const rows = Array.isArray(m.divergence) ? m.divergence : [];
    const body = r.divergence;
    while (body.rows.length > rows.length) body.deleteRow(-1);
    while (body.rows.length < rows.length) {
      const row = body.insertRow();
      for (let i = 0; i < 5; ++i) cell(row, '', i > 0 ? 'num' : '');
    }
    rows.forEach((d, i) => {
      const c = body.rows[i].cells;
      body.rows[i].dataset.object = String(d.object ?? '');
      c[0].textContent = String(d.object ?? '?');
      c[0].title = Number.isFinite(d.sequence) ? `same command: glove sample ${d.sequence}` : '';
      c[1].textContent = scaled(d.position_m, 1e3, 1);
      c[2].textContent = scaled(d.angle_rad, RAD_TO_DEG, 1);
      c[3].textContent = scaled(d.now_position_m, 1e3, 1);
      c[4].textContent = scaled(d.now_angle_rad, RAD_TO_DEG, 1);
    });
  }

  topicStats_(m) {
    for (const t of m.topics ?? []) {
      if (typeof t?.topic !== 'string') continue;
      let r = this.topicRows_.get(t.topic);
      if (!r) {
        const row = document.createElement('tr');
        row.dataset.topic = t.topic;
        cell(row, t.topic);
        r = { received: cell(row, '', 'num'), rate: cell(row, '', 'num'), p50: cell(row, '', 'num'), last: cell(row, '', 'num') };
        this.topicRows_.set(t.topic, r);
        this.el_.topics.appendChild(row);
      }
      r.received.textContent = Number.isFinite(t.received) ? String(t.received) : '–';
      r.rate.textContent = number(t.rate_hz, 1);
      r.p50.textContent = number(t.latency_ms_p50, 1);
      r.last.textContent = number(t.latency_ms_last, 1);
    }
  }
}
