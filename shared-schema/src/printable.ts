// Text of a message made safe to print: a usc file's own bytes (an error()
// message, a binary file's bytes quoted by a syntax error, a key) reach
// diagnostics, and a terminal would act on its escape sequences.

// C0 controls, DEL and the C1 controls (U+0080..U+009F, which some terminals read as ESC [).
const CONTROL = /[\u0000-\u001f\u007f-\u009f]/g;

const decimal = (byte: number): string => `\\${String(byte).padStart(3, '0')}`;

/**
 * TEXT with every control character written `\ddd` (each byte of its
 * UTF-8 encoding, three decimal digits, as LuaJIT's %q writes them:
 * ESC is `\027`, U+009B is `\194\155`), newlines included: one message, one
 * line. The runtime writes its messages the same way.
 */
export function printable(text: string): string {
  return text.replace(CONTROL, (c) => {
    const code = c.charCodeAt(0);
    return code < 0x80 ? decimal(code) : `${decimal(0xc2)}${decimal(code)}`;
  });
}
