// A client of the Foxglove WebSocket protocol v1 (the subset vdr-viz speaks, docs/viz.md):
// JSON text ops serverInfo / advertise / unadvertise / status from the server, subscribe from
// the client, and binary "message data" frames. It subscribes to every channel the server
// advertises and, when the connection is lost or cannot be made, tries again after
// `reconnectDelayMs` for as long as it runs.

export const SUBPROTOCOL = 'foxglove.websocket.v1';

// Binary opcode of a message data frame: byte 0, then uint32 LE subscription id, uint64 LE
// timestamp (ns, the sample's source stamp), then the payload.
export const OP_MESSAGE_DATA = 0x01;
const MESSAGE_DATA_HEADER_BYTES = 1 + 4 + 8;

const utf8 = new TextDecoder('utf-8', { fatal: true });

// Splits a binary frame into its parts. Throws an Error that says what is wrong with a frame
// that is too short or carries another opcode.
export function decodeMessageData(buffer) {
  const bytes = buffer instanceof ArrayBuffer ? new Uint8Array(buffer) : new Uint8Array(buffer.buffer, buffer.byteOffset, buffer.byteLength);
  if (bytes.byteLength < MESSAGE_DATA_HEADER_BYTES) {
    throw new Error(`binary frame of ${bytes.byteLength} bytes is shorter than the ${MESSAGE_DATA_HEADER_BYTES}-byte message data header`);
  }
  if (bytes[0] !== OP_MESSAGE_DATA) {
    throw new Error(`binary frame has opcode 0x${bytes[0].toString(16).padStart(2, '0')}, expected 0x01 (message data)`);
  }
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  return {
    subscriptionId: view.getUint32(1, true),
    timestampNs: view.getBigUint64(5, true),
    payload: utf8.decode(bytes.subarray(MESSAGE_DATA_HEADER_BYTES)),
  };
}

export class FoxgloveClient {
  // url: ws://host:port/. Callbacks (all optional):
  //   onConnectionChange(connected: bool)
  //   onServerInfo(info)                      the serverInfo op as received
  //   onMessage(channel, message, timestampNs) message = the parsed JSON payload, timestampNs BigInt
  //   onStatus(level, text)                    status ops from the server and the client's own problems
  constructor({ url, reconnectDelayMs = 1000, WebSocketImpl = globalThis.WebSocket, ...callbacks }) {
    this.url_ = url;
    this.reconnectDelayMs_ = reconnectDelayMs;
    this.WebSocket_ = WebSocketImpl;
    this.callbacks_ = callbacks;
    this.socket_ = null;         // non-null while a connection is open or being opened
    this.reconnectTimer_ = null; // non-null while a new attempt is scheduled
    this.running_ = false;
    this.connected = false;
    this.channels = new Map();      // channel id -> advertised channel, for this connection
    this.subscriptions = new Map(); // subscription id -> channel, for this connection
    this.nextSubscriptionId_ = 1;
    this.framesReceived = 0;        // message data frames, over every connection
  }

  start() {
    this.running_ = true;
    this.connect_();
  }

  stop() {
    this.running_ = false;
    clearTimeout(this.reconnectTimer_);
    this.reconnectTimer_ = null;
    if (this.socket_) this.socket_.close();
  }

  connect_() {
    this.reconnectTimer_ = null;
    let socket;
    try {
      socket = new this.WebSocket_(this.url_, [SUBPROTOCOL]);
    } catch (error) {
      this.report_(2, `cannot open ${this.url_}: ${error.message}`);
      this.scheduleReconnect_();
      return;
    }
    socket.binaryType = 'arraybuffer';
    this.socket_ = socket;
    socket.onopen = () => {
      if (socket.protocol !== SUBPROTOCOL) {
        this.report_(2, `server chose subprotocol "${socket.protocol}", expected ${SUBPROTOCOL}`);
      }
      this.setConnected_(true);
    };
    socket.onmessage = (event) => this.handleFrame_(event.data);
    // Every failure ends in close (an error event is always followed by one).
    socket.onclose = () => {
      if (this.socket_ !== socket) return;
      this.socket_ = null;
      this.channels.clear();
      this.subscriptions.clear();
      this.setConnected_(false);
      this.scheduleReconnect_();
    };
  }

  scheduleReconnect_() {
    if (!this.running_ || this.reconnectTimer_ !== null) return;
    this.reconnectTimer_ = setTimeout(() => this.connect_(), this.reconnectDelayMs_);
  }

  setConnected_(connected) {
    if (this.connected === connected) return;
    this.connected = connected;
    this.callbacks_.onConnectionChange?.(connected);
  }

  report_(level, text) {
    this.callbacks_.onStatus?.(level, text);
  }

  handleFrame_(data) {
    if (typeof data === 'string') {
      this.handleText_(data);
      return;
    }
    let frame;
    try {
      frame = decodeMessageData(data);
    } catch (error) {
      this.report_(2, error.message);
      return;
    }
    const channel = this.subscriptions.get(frame.subscriptionId);
    // A frame for a subscription that was just dropped (unadvertise) is not an error.
    if (!channel) return;
    let message;
    try {
      message = JSON.parse(frame.payload);
    } catch (error) {
      this.report_(2, `${channel.topic}: payload is not JSON: ${error.message}`);
      return;
    }
    this.framesReceived += 1;
    this.callbacks_.onMessage?.(channel, message, frame.timestampNs);
  }

  handleText_(text) {
    let op;
    try {
      op = JSON.parse(text);
    } catch (error) {
      this.report_(2, `text frame is not JSON: ${error.message}`);
      return;
    }
    switch (op.op) {
      case 'serverInfo':
        this.callbacks_.onServerInfo?.(op);
        break;
      case 'advertise':
        this.subscribeAll_(Array.isArray(op.channels) ? op.channels : []);
        break;
      case 'unadvertise':
        for (const channelId of op.channelIds ?? []) this.dropChannel_(channelId);
        break;
      case 'status':
        this.report_(op.level ?? 0, String(op.message ?? ''));
        break;
      default:
        // Ops of capabilities this client did not ask for are ignored, as the protocol allows.
        break;
    }
  }

  subscribeAll_(channels) {
    const subscriptions = [];
    for (const channel of channels) {
      if (typeof channel.id !== 'number' || typeof channel.topic !== 'string') {
        this.report_(2, `advertised channel without a numeric id and a topic: ${JSON.stringify(channel)}`);
        continue;
      }
      if (channel.encoding !== 'json') {
        this.report_(1, `${channel.topic}: encoding "${channel.encoding}" is not supported, not subscribed`);
        continue;
      }
      // A channel advertised again keeps its subscription.
      if (this.channels.has(channel.id)) continue;
      this.channels.set(channel.id, channel);
      const id = this.nextSubscriptionId_++;
      this.subscriptions.set(id, channel);
      subscriptions.push({ id, channelId: channel.id });
    }
    if (subscriptions.length > 0 && this.socket_) {
      this.socket_.send(JSON.stringify({ op: 'subscribe', subscriptions }));
    }
  }

  dropChannel_(channelId) {
    this.channels.delete(channelId);
    for (const [id, channel] of this.subscriptions) {
      if (channel.id === channelId) this.subscriptions.delete(id);
    }
  }
}
