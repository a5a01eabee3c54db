// Hands a file to the browser as a download (the user's own copy of the export).
import type { Download } from './store/state';

export function downloadText(d: Download, type = 'text/plain'): void {
  const url = URL.createObjectURL(new Blob([d.text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = d.name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  URL.revokeObjectURL(url);
}
