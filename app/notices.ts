// Text the page shows over the view: a blocking message in the centre (no WebGL2, a lost
// context), and at the bottom a progress bar for a model being loaded and the last load
// error. Everything goes in through textContent, never innerHTML: file names and parser
// messages come from the user's files.

export class Notices {
  private readonly message: HTMLElement;
  private readonly bar: HTMLElement;
  private readonly barLabel: HTMLElement;
  private readonly barProgress: HTMLProgressElement;
  private readonly error: HTMLElement;
  private readonly errorText: HTMLElement;
  private readonly notice: HTMLElement;

  constructor(messageBox: HTMLElement) {
    this.message = messageBox;
    const dock = el('div', 'notices');
    this.bar = el('div', 'load-progress');
    this.bar.hidden = true;
    this.barLabel = el('span', 'load-progress-label');
    this.barProgress = document.createElement('progress');
    this.barProgress.max = 1;
    this.bar.append(this.barLabel, this.barProgress);
    this.error = el('div', 'load-error');
    this.error.id = 'load-error';
    this.error.setAttribute('role', 'alert');
    this.error.hidden = true;
    this.errorText = el('span', 'load-error-text');
    const close = el('button', 'load-error-close');
    close.textContent = '\u00d7';
    close.title = 'Dismiss';
    close.addEventListener('click', () => (this.error.hidden = true));
    this.error.append(this.errorText, close);
    // What a loader skipped or changed in a file that still loaded (animations ignored, a
    // baked file's orders rebuilt): information, not an error.
    this.notice = el('div', 'load-notice');
    this.notice.id = 'load-notice';
    this.notice.setAttribute('role', 'status');
    this.notice.hidden = true;
    dock.append(this.bar, this.error, this.notice);
    document.body.appendChild(dock);
  }

  /** The centre message: for states that stop the demo (no WebGL2, lost context). */
  showMessage(text: string): void {
    this.message.textContent = text;
    this.message.hidden = false;
  }

  hideMessage(): void {
    this.message.hidden = true;
  }

  /** fraction null: an indeterminate bar (a stage that cannot report how far it is). */
  showProgress(label: string, fraction: number | null): void {
    this.barLabel.textContent = label;
    if (fraction === null) this.barProgress.removeAttribute('value');
    else this.barProgress.value = Math.max(0, Math.min(1, fraction));
    this.bar.hidden = false;
  }

  hideProgress(): void {
    this.bar.hidden = true;
  }

  showError(text: string): void {
    this.errorText.textContent = text;
    this.error.hidden = false;
  }

  hideError(): void {
    this.error.hidden = true;
  }

  /** The loader's notices for the file just loaded (at most 5 lines; the rest counted). */
  showNotices(messages: readonly string[]): void {
    if (messages.length === 0) return this.hideNotices();
    const shown = messages.slice(0, 5);
    if (messages.length > 5) shown.push(`(and ${messages.length - 5} more)`);
    this.notice.textContent = shown.join('\n');
    this.notice.hidden = false;
  }

  hideNotices(): void {
    this.notice.hidden = true;
  }

  get errorShown(): string | null {
    return this.error.hidden ? null : this.errorText.textContent;
  }
}

function el<K extends keyof HTMLElementTagNameMap>(tag: K, className: string): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  e.className = className;
  return e;
}
