// Text from the server (vehicle and task ids come from the operator's mission file) made safe to
// put into HTML templates and map tooltips, which parse HTML.
export function escapeHtml(value) {
  return String(value).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" })[c]);
}
