"""Mutation operators for the runtime's C and Lua, applied to one line at a
time. Each mutant is (line, column, operator, original text, replacement):
the driver (runtime_mutants.py) writes a copy of the file with that one
change, builds and runs the tests that cover the line.

The operators (names as in the reports):
  ROR  relational operator: < <= > >= == != (Lua ~=) to its neighbour
  AOR  arithmetic operator: + - * / % swapped, += -=, ++ --
  LCR  logical connective: && || (Lua and or) swapped
  CRP  integer constant: 0 -> 1, 1 -> 0, n -> n + 1
  NEG  condition negated: if (c) / while (c) -> if (!(c)) (Lua: not (c))
  SDL  statement deleted: a call or assignment statement on one line
       (not free(): a leak shows only under ASan, not in the mutation build)
  RET  return value replaced: return e; -> return 0; (Lua: return nil)

Text in comments and string literals is never mutated: the line is first
masked (masked() keeps its length, so columns stay true)."""
import re
from dataclasses import dataclass


@dataclass(frozen=True)
class Mutant:
    file: str  # path relative to the repository root
    line: int  # 1-based
    col: int  # 0-based column of the change
    op: str
    old: str  # the text replaced
    new: str  # what replaces it

    @property
    def id(self):
        return f"{self.file}:{self.line}:{self.col}:{self.op}"

    def apply(self, lines):
        """The file's lines (with their newlines) with this change made."""
        text = lines[self.line - 1]
        assert text[self.col:self.col + len(self.old)] == self.old, self.id
        out = list(lines)
        out[self.line - 1] = text[:self.col] + self.new + text[self.col + len(self.old):]
        return out


class _Masker:
    """Blanks comments and string literals across lines (C: /* */, //,
    "..." '...'; Lua: --, --[[ ]], [[ ]], "..." '...')."""

    def __init__(self, lua):
        self.lua = lua
        self.block_end = None  # the text that ends an open block comment or long string

    def mask(self, line):
        out, i, n = [], 0, len(line)
        while i < n:
            if self.block_end is not None:
                j = line.find(self.block_end, i)
                if j < 0:
                    out.append(" " * (n - i))
                    return "".join(out)
                out.append(" " * (j + len(self.block_end) - i))
                i = j + len(self.block_end)
                self.block_end = None
                continue
            c = line[i]
            if self.lua:
                m = re.match(r"(--)?\[(=*)\[", line[i:])
                if m:
                    self.block_end = "]" + m.group(2) + "]"
                    out.append(" " * len(m.group(0)))
                    i += len(m.group(0))
                    continue
                if line.startswith("--", i):
                    out.append(" " * (n - i))
                    break
            else:
                if line.startswith("/*", i):
                    self.block_end = "*/"
                    out.append("  ")
                    i += 2
                    continue
                if line.startswith("//", i):
                    out.append(" " * (n - i))
                    break
            if c in "\"'":
                j = i + 1
                while j < n and line[j] != c:
                    j += 2 if line[j] == "\\" else 1
                out.append(c + " " * (min(j, n) - i - 1) + (c if j < n else ""))
                i = j + 1
                continue
            out.append(c)
            i += 1
        return "".join(out)


def _closing_paren(text, start):
    """Index of the parenthesis closing the one at start, or -1."""
    depth = 0
    for i in range(start, len(text)):
        if text[i] == "(":
            depth += 1
        elif text[i] == ")":
            depth -= 1
            if depth == 0:
                return i
    return -1


C_ROR = {" < ": " <= ", " <= ": " < ", " > ": " >= ", " >= ": " > ", " == ": " != ", " != ": " == "}
LUA_ROR = {" < ": " <= ", " <= ": " < ", " > ": " >= ", " >= ": " > ", " == ": " ~= ", " ~= ": " == "}
AOR = {" + ": " - ", " - ": " + ", " * ": " / ", " / ": " * ", " % ": " * ", " += ": " -= ", " -= ": " += "}
C_LCR = {" && ": " || ", " || ": " && "}
LUA_LCR = {" and ": " or ", " or ": " and "}
C_KEYWORDS = {"return", "break", "continue", "goto", "case", "default", "typedef", "struct", "enum", "union",
              "static", "const", "extern", "if", "else", "for", "while", "do", "switch", "sizeof"}
# A type name starting a line starts a declaration, not a statement.
C_TYPE = re.compile(r"^\s*(unsigned|signed|int|long|short|char|double|float|size_t|ssize_t|uint\w*|int\w*|bool|void"
                    r"|ubx_\w+_t|struct|const|static|FILE|lua_State|pthread_\w+)\b")
INT = re.compile(r"(?<![\w.])(\d+)(?![\w.])")


def _ops_in(masked, table):
    for old, new in table.items():
        for m in re.finditer(re.escape(old), masked):
            yield m.start(), old, new


def _constants(masked):
    for m in INT.finditer(masked):
        before = masked[:m.start()].rstrip()
        if before.endswith("["):  # array sizes: a bigger buffer changes nothing observable
            continue
        v = int(m.group(1))
        yield m.start(), m.group(1), str(1 if v == 0 else 0 if v == 1 else v + 1)


def c_mutants(path, lines):
    masker, out = _Masker(lua=False), []
    prev_end = ";"
    for no, line in enumerate(lines, 1):
        masked = masker.mask(line.rstrip("\n"))
        code = masked.strip()
        if not code or code.startswith("#"):
            continue
        starts_statement = prev_end in (";", "{", "}", ":")
        prev_end = code[-1]
        found = []
        found += [(c, "ROR", o, n) for c, o, n in _ops_in(masked, C_ROR)]
        found += [(c, "AOR", o, n) for c, o, n in _ops_in(masked, AOR)]
        found += [(c, "AOR", o, n) for c, o, n in _ops_in(masked, {"++": "--", "--": "++"})]
        found += [(c, "LCR", o, n) for c, o, n in _ops_in(masked, C_LCR)]
        found += [(c, "CRP", o, n) for c, o, n in _constants(masked)]
        for m in re.finditer(r"\b(if|while) \(", masked):
            open_at = m.end() - 1
            close = _closing_paren(masked, open_at)
            if close > 0:
                cond = line[open_at:close + 1]
                found.append((open_at, "NEG", cond, "(!" + cond + ")"))
        m = re.match(r"^(\s*)return (.+);\s*$", masked)
        if m and m.group(2).strip() not in ("0", "NULL", "UBX_OK", "false"):
            col = len(m.group(1)) + len("return ")
            found.append((col, "RET", line[col:col + len(m.group(2))], "0"))
        first = re.match(r"^\s*([A-Za-z_]\w*)", masked)
        # free() is not deleted: the leak it makes shows only under ASan,
        # and the mutation build is the plain one.
        if (starts_statement and code.endswith(";") and first and first.group(1) not in C_KEYWORDS
                and first.group(1) != "free"
                and not C_TYPE.match(masked) and masked.count("(") == masked.count(")")
                and re.match(r"^\s*[A-Za-z_][\w.\->\[\]]*\s*(\(|=|\+=|-=|\|=|&=|\+\+|--)", masked)):
            col = len(line) - len(line.lstrip())
            found.append((col, "SDL", line[col:len(line.rstrip())], ";"))
        out += [Mutant(path, no, c, op, o, n) for c, op, o, n in found]
    return out


def lua_mutants(path, lines):
    masker, out = _Masker(lua=True), []
    for no, line in enumerate(lines, 1):
        masked = masker.mask(line.rstrip("\n"))
        code = masked.strip()
        if not code:
            continue
        found = []
        found += [(c, "ROR", o, n) for c, o, n in _ops_in(masked, LUA_ROR)]
        found += [(c, "AOR", o, n) for c, o, n in _ops_in(masked, AOR)]
        found += [(c, "LCR", o, n) for c, o, n in _ops_in(masked, LUA_LCR)]
        found += [(c, "CRP", o, n) for c, o, n in _constants(masked)]
        for m in re.finditer(r"\b(if|elseif|while) (.+?) (then|do)\b", masked):
            s, e = m.start(2), m.end(2)
            found.append((s, "NEG", line[s:e], "not (" + line[s:e] + ")"))
        m = re.match(r"^(\s*)return (.+?)\s*$", masked)
        if m and m.group(2) not in ("nil", "end"):
            col = len(m.group(1)) + len("return ")
            expr = line[col:col + len(m.group(2))]
            if expr.endswith(" end"):  # return x end: keep the end
                expr = expr[:-4]
            found.append((col, "RET", expr, "nil"))
        if (re.match(r"^\s*[A-Za-z_][\w.:\[\]\"]*\s*(\(.*\)|=[^=].*)$", masked) and not code.startswith("local ")
                and masked.count("(") == masked.count(")") and not re.search(r"\bfunction\b|\{\s*$|\(\s*$", code)):
            col = len(line) - len(line.lstrip())
            found.append((col, "SDL", line[col:len(line.rstrip())], "do end"))
        out += [Mutant(path, no, c, op, o, n) for c, op, o, n in found]
    return out


def mutants_of(path, text):
    lines = text.splitlines(keepends=True)
    return (lua_mutants if path.endswith(".lua") else c_mutants)(path, lines)
