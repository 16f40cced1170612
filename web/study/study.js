// kinvis depth study page (plain JS, no dependencies). The manifest comes from study-data.js
// (window.KINVIS_STUDY, the same content as study.json). Flow: welcome + consent -> practice
// trial(s) -> the participant's trials in their counterbalanced order -> results, which are
// offered as CSV/JSON downloads and POSTed to `kinvis study serve` when the page came from it.
// Each trial shows a static image or a looping video; the participant clicks the highest and
// then the lowest point within the time limit. A click is stored in image pixels (px, py from
// the top-left of the stimulus, whatever size it is displayed at) and as the ground point (x, y)
// of the manifest's orthographic mapping.
"use strict";

(function () {
  const study = window.KINVIS_STUDY;
  const $ = (id) => document.getElementById(id);
  const CSV_HEADER = "participant,session,trial,practice,dataset,condition,task,px,py,x,y,time_ms,timed_out";

  const state = {
    participant: 0,
    session: "",
    trials: [],       // {practice, number, dataset, condition}
    index: -1,
    answers: [],      // rows, see CSV_HEADER
    phase: "welcome", // welcome | ready | trial | done
    saved: null,      // server reply, once stored
  };
  window.kinvisStudy = state;  // for the experimenter's console and automated tests

  function show(id) {
    for (const s of document.querySelectorAll(".screen")) s.hidden = s.id !== id;
    state.phase = id;
    document.body.dataset.phase = id;
  }

  function randomSession() {
    const bytes = new Uint8Array(6);
    crypto.getRandomValues(bytes);
    return Array.from(bytes, (b) => b.toString(36).padStart(2, "0")).join("").slice(0, 10);
  }

  function datasetById(id) {
    if (study.practice && study.practice.id === id) return study.practice;
    return study.datasets.find((d) => d.id === id);
  }

  function groundFromPixel(px, py) {
    const m = study.mapping, w = study.image.width, h = study.image.height;
    return { x: m.x_min + (px / w) * (m.x_max - m.x_min), y: m.y_max - (py / h) * (m.y_max - m.y_min) };
  }

  // ---- welcome ----------------------------------------------------------------------------
  function setupWelcome() {
    if (!study) {
      $("no-study").hidden = false;
      return;
    }
    $("seconds").textContent = String(study.seconds);
    const practiceTrials = study.practice ? study.conditions.length : 0;
    $("practice-line").textContent = practiceTrials === 0 ? "Every surface counts (there is no practice)."
      : practiceTrials === 1 ? "The first surface is a practice trial; it does not count."
      : "The first " + practiceTrials + " surfaces are practice trials; they do not count.";
    const params = new URLSearchParams(location.search);
    if (params.get("participant")) $("participant").value = params.get("participant");
    const update = () => {
      const n = Number($("participant").value);
      $("start").disabled = !($("consent").checked && Number.isInteger(n) && n >= 1);
    };
    $("participant").addEventListener("input", update);
    $("consent").addEventListener("change", update);
    update();
    $("start").addEventListener("click", start);
  }

  function start() {
    state.participant = Number($("participant").value);
    state.session = randomSession();
    const rows = study.participants;
    const row = rows[(state.participant - 1) % rows.length];
    state.trials = [];
    if (study.practice) {
      // One practice trial per condition, so every kind of display is seen before the study.
      study.conditions.forEach((c, k) => state.trials.push({ practice: true, number: k + 1, dataset: study.practice.id, condition: c }));
    }
    row.trials.forEach((t, k) => state.trials.push({ practice: false, number: k + 1, dataset: t.dataset, condition: t.condition }));
    state.index = -1;
    next();
  }

  // ---- trials -----------------------------------------------------------------------------
  function next() {
    state.index += 1;
    if (state.index >= state.trials.length) return finish();
    const t = state.trials[state.index];
    const realCount = state.trials.filter((x) => !x.practice).length;
    const practiceCount = state.trials.length - realCount;
    if (t.practice) {
      $("ready-title").textContent = "Practice " + t.number + " of " + practiceCount;
      $("ready-text").textContent = "This one does not count. Click the highest point, then the lowest point.";
    } else {
      $("ready-title").textContent = "Surface " + t.number + " of " + realCount;
      $("ready-text").textContent = t.number === 1 && practiceCount > 0
        ? "The practice is over; from now on every answer counts." : "Ready for the next surface?";
    }
    show("ready");
    $("go").focus();
  }

  let trialTimer = null;

  function runTrial() {
    const t = state.trials[state.index];
    const d = datasetById(t.dataset);
    const src = d.stimuli[t.condition];
    const still = $("still"), movie = $("movie"), stage = $("stage");
    const isVideo = /\.(webm|mp4)$/i.test(src);
    $("marks").textContent = "";
    stage.dataset.dataset = t.dataset;
    stage.dataset.condition = t.condition;
    stage.dataset.practice = t.practice ? "1" : "0";
    stage.dataset.onset = "";
    $("progress").textContent = t.practice ? "Practice" : "Surface " + t.number;
    const trial = { t, tasks: study.task.order.slice(), onset: 0, done: false };
    const media = isVideo ? movie : still;
    still.hidden = isVideo;
    movie.hidden = !isVideo;
    prompt(trial);
    $("countdown").textContent = "";
    show("trial");

    const begin = () => {
      if (trial.onset) return;
      trial.onset = performance.now();
      stage.dataset.onset = String(trial.onset);
      tick(trial);
    };
    if (isVideo) {
      still.removeAttribute("src");
      movie.onplaying = begin;
      movie.onerror = () => { $("prompt").textContent = "This video cannot be played in this browser (" + src + ")."; };
      movie.src = src;
      movie.currentTime = 0;
      const p = movie.play();
      if (p && p.catch) p.catch(() => {});
    } else {
      movie.pause();
      movie.removeAttribute("src");
      movie.load();
      still.onload = begin;
      still.src = src;
      if (still.complete && still.naturalWidth > 0) begin();
    }
    stage.onclick = (e) => {
      if (!trial.onset || trial.done || trial.tasks.length === 0) return;
      const r = media.getBoundingClientRect();
      const px = ((e.clientX - r.left) * study.image.width) / r.width;
      const py = ((e.clientY - r.top) * study.image.height) / r.height;
      if (px < 0 || py < 0 || px > study.image.width || py > study.image.height) return;
      const task = trial.tasks.shift();
      record(trial, task, px, py, performance.now() - trial.onset, false);
      const mark = document.createElement("div");
      mark.className = "mark " + task;
      mark.style.left = ((e.clientX - r.left) / r.width) * 100 + "%";
      mark.style.top = ((e.clientY - r.top) / r.height) * 100 + "%";
      $("marks").appendChild(mark);
      if (trial.tasks.length === 0) end(trial, 350);
      else prompt(trial);
    };
  }

  function prompt(trial) {
    const task = trial.tasks[0];
    $("stage").dataset.task = task || "";
    if (task) $("prompt").textContent = study.task[task];
  }

  function tick(trial) {
    if (trial.done) return;
    const left = study.seconds * 1000 - (performance.now() - trial.onset);
    const cd = $("countdown");
    cd.textContent = Math.max(0, Math.ceil(left / 1000)) + " s";
    cd.classList.toggle("low", left < 5000);
    if (left <= 0) {
      // Time is up: every click not made yet is recorded as timed out (it counts as wrong).
      for (const task of trial.tasks.splice(0)) record(trial, task, null, null, study.seconds * 1000, true);
      return end(trial, 0);
    }
    trialTimer = setTimeout(() => tick(trial), Math.min(100, Math.max(10, left)));
  }

  function end(trial, delay) {
    trial.done = true;
    clearTimeout(trialTimer);
    $("stage").dataset.task = "";
    setTimeout(() => {
      $("movie").pause();
      next();
    }, delay);
  }

  function record(trial, task, px, py, timeMs, timedOut) {
    const t = trial.t;
    const g = px === null ? null : groundFromPixel(px, py);
    state.answers.push({
      participant: state.participant, session: state.session, trial: t.number, practice: t.practice ? 1 : 0,
      dataset: t.dataset, condition: t.condition, task,
      px: px === null ? "" : px.toFixed(2), py: py === null ? "" : py.toFixed(2),
      x: g ? g.x.toFixed(5) : "", y: g ? g.y.toFixed(5) : "",
      time_ms: Math.round(timeMs), timed_out: timedOut ? 1 : 0,
    });
  }

  // ---- results ----------------------------------------------------------------------------
  function csvText() {
    const cols = CSV_HEADER.split(",");
    return [CSV_HEADER].concat(state.answers.map((a) => cols.map((c) => a[c]).join(","))).join("\n") + "\n";
  }

  function jsonText() {
    return JSON.stringify({
      format: "kinvis-study-results", participant: state.participant, session: state.session,
      user_agent: navigator.userAgent, finished: new Date().toISOString(),
      conditions: study.conditions, seconds: study.seconds, answers: state.answers,
    }, null, 1) + "\n";
  }

  function baseName() {
    return "kinvis-study-p" + String(state.participant).padStart(3, "0") + "-" + state.session;
  }

  function download(text, type, name) {
    const url = URL.createObjectURL(new Blob([text], { type }));
    const a = document.createElement("a");
    a.href = url;
    a.download = name;
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 1000);
  }

  async function finish() {
    show("done");
    const status = $("save-status");
    $("download-csv").onclick = () => download(csvText(), "text/csv", baseName() + ".csv");
    $("download-json").onclick = () => download(jsonText(), "application/json", baseName() + ".json");
    if (!location.protocol.startsWith("http")) {
      status.textContent = "Please download the answers and give the file to the experimenter.";
      document.body.dataset.saved = "no-server";
      return;
    }
    status.textContent = "Saving the answers...";
    try {
      const reply = await fetch("results?participant=" + state.participant + "&session=" + state.session,
                                { method: "POST", headers: { "Content-Type": "text/csv" }, body: csvText() });
      if (!reply.ok) throw new Error((await reply.text()) || reply.statusText);
      state.saved = await reply.json();
      status.textContent = "The answers are saved (" + state.saved.saved + "). You may also download a copy.";
      document.body.dataset.saved = "server";
    } catch (err) {
      status.textContent = "The answers could not be stored on the server (" + err.message +
        "). Please download them and give the file to the experimenter.";
      document.body.dataset.saved = "failed";
    }
  }

  setupWelcome();
  $("go").addEventListener("click", runTrial);
  show("welcome");
})();
