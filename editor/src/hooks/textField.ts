// Whether a key event goes to a text field (the browser's own keys are meant there, not the editor's).
export function inTextField(e: KeyboardEvent): boolean {
  const t = e.target;
  return t instanceof HTMLElement && (t.isContentEditable || ['INPUT', 'TEXTAREA', 'SELECT'].includes(t.tagName));
}
