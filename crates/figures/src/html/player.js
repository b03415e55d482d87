// The walk's player: play/pause and a time scrubber over the SMIL animation of the inline
// SVG (its document clock: pauseAnimations, setCurrentTime, getCurrentTime). The clock
// and the scrubber follow the animation; `data-time` on the player holds the loop time
// shown, in seconds.
(function () {
  "use strict";
  var box = document.getElementById("walk-player");
  if (!box) {
    return;
  }
  var svg = box.querySelector("svg");
  var loop = parseFloat(box.dataset.loop);
  var button = document.getElementById("walk-play");
  var scrub = document.getElementById("walk-scrub");
  var clock = document.getElementById("walk-clock");
  var playing = true;
  function show() {
    var t = svg.getCurrentTime() % loop;
    scrub.value = t.toFixed(3);
    clock.textContent = t.toFixed(2) + " s of " + loop.toFixed(2) + " s";
    box.dataset.time = t.toFixed(3);
  }
  button.addEventListener("click", function () {
    if (playing) {
      svg.pauseAnimations();
      button.textContent = "Play";
    } else {
      svg.unpauseAnimations();
      button.textContent = "Pause";
    }
    playing = !playing;
    box.dataset.playing = String(playing);
  });
  scrub.addEventListener("input", function () {
    svg.setCurrentTime(parseFloat(scrub.value));
    show();
  });
  box.dataset.playing = "true";
  show();
  window.setInterval(show, 50);
})();
