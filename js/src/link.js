// A panel's link to the kernel. A move is sent as one message tagged with a sequence number; while one is
// unanswered (two, while the kernel answers a drag), later moves are coalesced into the latest, and an answer
// older than what is drawn is not drawn. An answer later than WAIT_MS shows the "waiting for the kernel" mark.

const WAIT_MS = 400;
const PIPELINE_MS = 250;  // an answer this recent: a second move may be on its way (see canSend)

/** The link's state: localSeq, the latest change made in the page; shownSeq, the change what is drawn shows;
 * flight, the moves sent and unanswered; pending, a move waiting to be sent ({final}). */
export function newLink(model, mark, stats, seq) {
  return { model, mark, stats, localSeq: seq, shownSeq: seq, flight: [], pending: null, answeredAt: -Infinity, waitTimer: null };
}

function setWaiting(link, on) {
  link.mark.textContent = on ? `waiting for the kernel: ${link.model.get("hint")}` : "";
  link.mark.style.display = on ? "block" : "none";
}

function answeredAll(link) {
  setWaiting(link, false);
  clearTimeout(link.waitTimer);
}

// A kernel that answered a moment ago is answering a drag: one more move may travel while it computes (on a
// loaded machine the round trip, not the kernel, sets the paints per second). One that has been silent may be
// busy: moves wait for its answer, coalesced into the latest.
function canSend(link) {
  return link.flight.length === 0 || (link.flight.length < 2 && performance.now() - link.answeredAt < PIPELINE_MS);
}

const sanitized = (v) => Object.fromEntries(Object.entries(v).map(([k, x]) => [k, typeof x === "number" && !Number.isFinite(x) ? null : x]));

function send(link, values, final) {
  link.flight.push(link.localSeq);
  link.stats.sent += 1;
  try {
    link.model.send({ kind: "set", seq: link.localSeq, values: sanitized(values), final });
  } catch (err) {
    link.flight.pop();
    setWaiting(link, true);
    return;
  }
  clearTimeout(link.waitTimer);
  link.waitTimer = setTimeout(() => { if (link.flight.length) setWaiting(link, true); }, WAIT_MS);
}

/** A change made in the page: its sequence number (the page marks it drawn with `drawn`, then `offer`s it). */
export function nextSeq(link) {
  link.localSeq = Math.max(link.localSeq, link.shownSeq) + 1;
  return link.localSeq;
}

/** What is drawn now shows the latest change made in the page (a preview drew it). */
export function drawn(link) {
  link.shownSeq = link.localSeq;
}

/** Send the values now, or keep the move pending (coalesced: final if any of the moves was) until an answer. */
export function offer(link, values, final) {
  if (canSend(link)) send(link, values, final);
  else link.pending = { final: (link.pending && link.pending.final) || final };
}

/** A scene came from the kernel: settle the moves it answers. Returns {draw, values}: whether to draw it (it is
 * not older than what is drawn, or it came from code) and whether to take its values too (it answers the latest
 * change made in the page). */
export function answered(link, next) {
  link.stats.replies += 1;
  if (link.flight.length && next.seq >= link.flight[0]) {
    link.flight = link.flight.filter((seq) => seq > next.seq);
    link.answeredAt = performance.now();
    if (!link.flight.length) answeredAll(link);
  }
  link.localSeq = Math.max(link.localSeq, next.seq);
  if (!(next.seq >= link.shownSeq || next.from_code)) {
    link.stats.dropped += 1;
    return { draw: false, values: false };
  }
  link.shownSeq = next.seq;
  return { draw: true, values: next.seq >= link.localSeq || next.from_code };
}

/** After an answer: send the pending move, if the link may. */
export function flush(link, values) {
  if (link.pending && canSend(link)) { const p = link.pending; link.pending = null; send(link, values, p.final); }
}

/** Say hello: a saved notebook reopened without a kernel, or a kernel still busy: the mark says so until it
 * answers (see onHello). */
export function greet(link) {
  try { link.model.send({ kind: "hello" }); } catch (err) { /* no kernel */ }
  link.waitTimer = setTimeout(() => setWaiting(link, true), WAIT_MS);
}

/** The listener of the kernel's answer to hello. */
export function onHello(link) {
  return (msg) => { if (msg && msg.kind === "hello") answeredAll(link); };
}

export function closeLink(link) {
  clearTimeout(link.waitTimer);
}
