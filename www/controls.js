// @ts-check
// The parameter controls: every `input[data-param]` of the page (a slider and
// a number box per parameter, named by the schema), how their positions map
// to values, and putting them in line with a Model. No wasm import: the
// caller hands in the Model.

/** @typedef {import("./pkg/forcetrack_web.js").Model} Model */
/**
 * A row of Model.schema(): what the controls use of it.
 * @typedef {{ name: string, symbol: string, meaning: string, unit: string, min: number, max: number }} ParamSpec
 */

/** How long typing must pause before a number box applies its value, ms. */
const TYPING_PAUSE_MS = 800;

/** A slider and a number box per parameter name. */
export class Controls {
  /** @param {ParentNode} root */
  constructor(root) {
    /** @type {Map<string, {range?: HTMLInputElement, number?: HTMLInputElement}>} */
    this.byName = new Map();
    for (const input of root.querySelectorAll(/** @type {"input"} */ ("input[data-param]"))) {
      const name = input.dataset.param ?? "";
      const pair = this.byName.get(name) ?? {};
      if (input.type === "range") pair.range = input;
      else pair.number = input;
      this.byName.set(name, pair);
    }
  }

  /** @param {string} name */
  has(name) {
    return this.byName.has(name);
  }

  /**
   * True for a logarithmic slider (its position is log₁₀ of the value).
   * @param {string} name
   */
  isLog(name) {
    return this.byName.get(name)?.range?.dataset.scale === "log";
  }

  /**
   * The label text of a parameter, for messages ("F_d desired force (N)"):
   * a subscript as `_e`, as the messages' symbols write it (its text alone
   * would read "ke stiffness").
   * @param {string} name
   */
  label(name) {
    const pair = this.byName.get(name);
    const input = pair?.range ?? pair?.number;
    const label = input?.id ? input.ownerDocument.querySelector(`label[for="${input.id}"]`) : null;
    if (!label) return name;
    /** @type {(node: Node) => string} */
    const text = (node) => node.nodeName === "SUB"
      ? `_${node.textContent}`
      : node.childNodes.length > 0 ? [...node.childNodes].map(text).join("") : node.textContent ?? "";
    return text(label).replace(/\s+/g, " ").trim();
  }

  /**
   * A value as the number box shows it.
   * @param {string} name
   * @param {number} value
   */
  format(name, value) {
    if (!Number.isFinite(value)) return "";
    if (this.isLog(name)) return Number(value.toPrecision(3)).toExponential();
    return String(Number(value.toPrecision(5)));
  }

  /**
   * The value at a slider position, rounded as the box shows it (so the box, the link and the CLI command agree).
   * @param {string} name
   * @param {number} position
   */
  valueAt(name, position) {
    return this.rounded(name, this.isLog(name) ? 10 ** position : position);
  }

  /**
   * `value` to the digits its box shows (3 significant on a log slider, 5
   * otherwise): what a slider loads, so that what the box shows is the
   * value in use (a log slider's 10^-6.35 was 4.466835921509635e-7 in
   * the Model and the link while the box read 4.47e-7).
   * @param {string} name
   * @param {number} value
   */
  rounded(name, value) {
    if (!Number.isFinite(value) || value === 0) return value;
    return Number(value.toPrecision(this.isLog(name) ? 3 : 5));
  }

  /**
   * The slider position of a value (as far as the slider reaches).
   * @param {string} name
   * @param {number} value
   */
  positionOf(name, value) {
    return this.isLog(name) ? Math.log10(Math.max(value, 1e-300)) : value;
  }

  /**
   * Moves the slider to `value`; also the number box unless `sliderOnly`.
   * @param {string} name
   * @param {number} value
   * @param {{ sliderOnly?: boolean }} [options]
   */
  show(name, value, { sliderOnly = false } = {}) {
    const pair = this.byName.get(name);
    if (pair?.range) pair.range.value = String(this.positionOf(name, value));
    if (pair?.number && !sliderOnly) {
      pair.number.value = this.format(name, value);
      pair.number.dispatchEvent(new Event("forcetrack:shown"));
    }
  }

  /**
   * Puts every control in line with the Model's values.
   * @param {Model} model
   */
  syncWith(model) {
    for (const name of this.byName.keys()) this.show(name, model.get_param(name));
  }

  /**
   * Marks the number boxes of the names in `bad` invalid, the others valid.
   * @param {{ has: (name: string) => boolean }} bad
   */
  markInvalid(bad) {
    for (const [name, pair] of this.byName) {
      const invalid = String(bad.has(name));
      if (pair.number && pair.number.getAttribute("aria-invalid") !== invalid) pair.number.setAttribute("aria-invalid", invalid);
    }
  }

  /**
   * Gives each control the schema's one-line meaning: as the label's
   * tooltip (hover), and as a line under the control shown while it is
   * hovered or focused, which its inputs name as their description (screen
   * readers read it on focus).
   * @param {ParamSpec[]} schema
   */
  describe(schema) {
    this.ranges = new Map(schema.map((spec) => [spec.name, spec]));
    for (const spec of schema) {
      const pair = this.byName.get(spec.name);
      const input = pair?.range ?? pair?.number;
      if (!input) continue;
      const document = input.ownerDocument;
      const label = pair?.range ? document.querySelector(`label[for="${pair.range.id}"]`) : null;
      const text = `${spec.symbol}: ${spec.meaning}`;
      if (label instanceof HTMLElement && !label.title) label.title = text;
      const row = input.closest(".control");
      if (!row || row.querySelector(".meaning")) continue;
      const meaning = document.createElement("p");
      meaning.className = "meaning";
      meaning.id = `meaning-${spec.name}`;
      meaning.textContent = text;
      row.append(meaning);
      for (const element of [pair?.range, pair?.number]) element?.setAttribute("aria-describedby", meaning.id);
    }
  }

  /**
   * Calls `onValue(name, value)` when a slider moves or a number is typed,
   * and `onNotANumber(name, text)` for a box that holds no number.
   * @param {(name: string, value: number) => void} onValue
   * @param {(name: string, text: string) => void} onNotANumber
   */
  listen(onValue, onNotANumber) {
    for (const [name, pair] of this.byName) {
      const slider = pair.range;
      slider?.addEventListener("input", () => {
        const value = this.valueAt(name, Number(slider.value));
        onValue(name, value);
        // The box after the redraw onValue may make: a box's new value,
        // before it, makes Chromium recompute styles within the draw.
        if (pair.number) {
          pair.number.value = this.format(name, value);
          pair.number.dispatchEvent(new Event("forcetrack:shown"));
        }
      });
      // A box applies what was typed only once it is complete: on Enter or
      // leaving the box ("change"), or after a pause in typing; never a
      // prefix on every keystroke (typing 1e400 must not run 1e4 first).
      const box = pair.number;
      if (!box) continue;
      /** @type {ReturnType<typeof setTimeout> | undefined} */
      let pause;
      let applied = box.value;
      const apply = () => {
        clearTimeout(pause);
        if (box.disabled) return; // (f_max's box while its limit is off)
        const text = box.value.trim();
        if (text === applied) return;
        applied = text;
        const value = Number(text);
        // NaN is not a number; ±∞ (1e400) is one the Model refuses by its range.
        if (text === "" || Number.isNaN(value)) {
          // A number box holds "" both when it is empty and for text that
          // is no double (1e400, 1e): what was typed cannot be read back, so
          // the message says what it may have been and what is allowed.
          const spec = this.ranges?.get(name);
          const range = spec ? ` (allowed ${spec.min} to ${spec.max}${spec.unit ? ` ${spec.unit}` : ""})` : "";
          const why = box.validity?.badInput
            ? "what was typed is not a number, or beyond what a double holds (±1.8e308)"
            : text === ""
              ? "no number in the box: it is empty, or its number is beyond what a double holds (±1.8e308)"
              : `"${text}" is not a number`;
          onNotANumber(name, `${why}${range}`);
          return;
        }
        // The slider follows as far as it can; the Model decides what is allowed.
        this.show(name, value, { sliderOnly: true });
        onValue(name, value);
      };
      box.addEventListener("input", () => {
        clearTimeout(pause);
        pause = setTimeout(apply, TYPING_PAUSE_MS);
      });
      box.addEventListener("change", apply);
      box.addEventListener("keydown", (event) => {
        if (event.key === "Enter") apply();
      });
      // What a slider or a preset puts in the box is applied already.
      box.addEventListener("forcetrack:shown", () => {
        clearTimeout(pause);
        applied = box.value.trim();
      });
    }
  }
}
