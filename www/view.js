// How the panels are shown and kept: the view (light, dark, projector; "as
// the system" follows prefers-color-scheme) and the figure's export as SVG
// or PNG. Both draw through the Figure, with the code the canvases use.

/**
 * Sets the page's and the Figure's view now (before the first draw) and
 * whenever the choice or the system's preference changes; `onChange`
 * redraws after a change.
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
  const canvas = document.getElementById("plot-force");
  return {
    width: Math.max(320, Math.round(canvas.clientWidth)),
    height: Math.max(200, Math.round(canvas.clientHeight)),
  };
}

/** The Download SVG / PNG buttons: the panel chosen, or all five stacked. */
export function wireFigureExport({ figure, shown, download, status }) {
  const which = document.getElementById("export-panel");
  const name = (extension) => {
    const panel = which.value === "all" ? "" : `-${which.value}`;
    return `${shown().file_stem()}${panel}.${extension}`;
  };
  document.getElementById("export-svg").addEventListener("click", () => {
    if (shown().is_empty()) return;
    const { width, height } = panelSize();
    try {
      const svg = figure.svg(shown(), which.value, width, height);
      download(name("svg"), new Blob([svg], { type: "image/svg+xml" }));
      status.textContent = `saved ${name("svg")}`;
    } catch (error) {
      status.textContent = `the SVG could not be drawn: ${error instanceof Error ? error.message : error}`;
    }
  });
  document.getElementById("export-png").addEventListener("click", () => {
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
      status.textContent = `saved ${file}`;
    }, "image/png");
  });
}
