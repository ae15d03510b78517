// @ts-check
// How the panels are shown and kept: the view (light, dark, projector; "as
// the system" follows prefers-color-scheme) and the figure's export as SVG
// or PNG. Both draw through the Figure, with the code the canvases use.
// Also when what is off screen follows a new run (afterNextPaint,
// offscreenFollower).

/** @typedef {import("./pkg/forcetrack_web.js").Figure} Figure */
/** @typedef {import("./pkg/forcetrack_web.js").Run} Run */

/**
 * Runs `work` once the browser has rendered the next frame: a task queued
 * from an animation frame's callback runs after that frame's paint.
 * @param {() => void} work
 */
export function afterNextPaint(work) {
  requestAnimationFrame(() => setTimeout(work, 0));
}

/**
 * Keeps what a new run changes in `element` in step with the plots through
 * `update()`: at once while `element` is on screen, so no frame shows it for
 * another run; else in a task after the frame's paint, once for the latest
 * run however many came in between (off screen, that work was part of every
 * input's frame for nothing seen). `changed()` says a new run is shown,
 * `catchUp()` updates now if behind (before anything reads the element),
 * `behind` says whether it is. Created before other observers of `element`,
 * it catches up before theirs run when the element comes into view.
 * @param {Element} element
 * @param {() => void} update
 */
export function offscreenFollower(element, update) {
  let onScreen = false;
  let behind = false;
  let queued = false;
  const catchUp = () => {
    if (!behind) return;
    behind = false;
    update();
  };
  new IntersectionObserver((entries) => {
    onScreen = entries[entries.length - 1].isIntersecting;
    if (onScreen) catchUp();
  }).observe(element);
  return {
    changed() {
      behind = true;
      if (onScreen) catchUp();
      else if (!queued) {
        queued = true;
        afterNextPaint(() => {
          queued = false;
          catchUp();
        });
      }
    },
    catchUp,
    get behind() {
      return behind;
    },
  };
}

/**
 * Sets the page's and the Figure's view now (before the first draw) and
 * whenever the choice or the system's preference changes; `onChange`
 * redraws after a change.
 * @param {{ select: HTMLSelectElement, figure: Figure, onChange: () => void }} parts
 */
export function wireView({ select, figure, onChange }) {
  const dark = window.matchMedia("(prefers-color-scheme: dark)");
  const apply = () => {
    const view = select.value === "auto" ? (dark.matches ? "dark" : "light") : select.value;
    figure.set_theme(view);
    document.documentElement.dataset.view = view;
  };
  const change = () => {
    apply();
    onChange();
  };
  select.addEventListener("change", change);
  dark.addEventListener("change", () => {
    if (select.value === "auto") change();
  });
  apply();
}

/** Width × height of one panel's canvas on screen, CSS px (the export's size). */
function panelSize() {
  const canvas = /** @type {HTMLCanvasElement} */ (document.getElementById("plot-force"));
  return {
    width: Math.max(320, Math.round(canvas.clientWidth)),
    height: Math.max(200, Math.round(canvas.clientHeight)),
  };
}

/**
 * The Download SVG / PNG buttons: the panel chosen, or all five stacked;
 * `note()` is said after the saved file's name (whether it is the last good
 * run rather than the controls' values).
 * @param {{ figure: Figure, shown: () => Run, download: (name: string, blob: Blob) => void, status: HTMLElement, note: () => string }} parts
 */
export function wireFigureExport({ figure, shown, download, status, note }) {
  const which = /** @type {HTMLSelectElement} */ (document.getElementById("export-panel"));
  /** @param {string} extension */
  const name = (extension) => {
    const panel = which.value === "all" ? "" : `-${which.value}`;
    return `${shown().file_stem()}${panel}.${extension}`;
  };
  /** @type {HTMLButtonElement} */ (document.getElementById("export-svg")).addEventListener("click", () => {
    if (shown().is_empty()) return;
    const { width, height } = panelSize();
    try {
      const svg = figure.svg(shown(), which.value, width, height);
      download(name("svg"), new Blob([svg], { type: "image/svg+xml" }));
      status.textContent = `saved ${name("svg")}${note()}`;
    } catch (error) {
      status.textContent = `the SVG could not be drawn: ${error instanceof Error ? error.message : error}`;
    }
  });
  /** @type {HTMLButtonElement} */ (document.getElementById("export-png")).addEventListener("click", () => {
    if (shown().is_empty()) return;
    const { width, height } = panelSize();
    const canvas = document.createElement("canvas");
    try {
      figure.draw_export(canvas, shown(), which.value, width, height, 2);
    } catch (error) {
      status.textContent = `the PNG could not be drawn: ${error instanceof Error ? error.message : error}`;
      return;
    }
    const file = name("png");
    canvas.toBlob((blob) => {
      if (!blob) {
        status.textContent = "the PNG could not be encoded";
        return;
      }
      download(file, blob);
      status.textContent = `saved ${file}${note()}`;
    }, "image/png");
  });
}
