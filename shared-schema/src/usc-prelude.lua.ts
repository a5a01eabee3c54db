// The Lua side of the sandboxed usc reader (see usc-reader.ts): the
// environment a .usc file runs in, `bd` and `utils`, and the serializer that
// hands the returned system to JavaScript as JSON. Runs in Lua 5.1 (the VM
// of the reader) and gives usc files the libraries as LuaJIT 2.1 has them.
import { MAX_NESTING } from './limits.js';
import { USC_GUARD } from './usc-guard.lua.js';

export const USC_PRELUDE = String.raw`
local host_resolve, host_text, host_print, host_system, host_json, host_limited, host_utils, host_charge, host_running =
  HOST_RESOLVE, HOST_TEXT, HOST_PRINT, HOST_SYSTEM, HOST_JSON, HOST_LIMITED, HOST_UTILS, HOST_CHARGE, HOST_RUNNING
HOST_RESOLVE, HOST_TEXT, HOST_PRINT, HOST_SYSTEM, HOST_JSON, HOST_LIMITED, HOST_UTILS, HOST_CHARGE, HOST_RUNNING = nil, nil, nil, nil, nil, nil, nil, nil, nil
-- Tables deeper than this from the file's system are not serialized (tagged
-- $type deep): JSON.parse and the checks in JavaScript stay far from their
-- stack's end, and the check of section 2 (MAX_NESTING per value) refuses
-- a value long before.
local SERIALIZED_NESTING = ${5 * MAX_NESTING}
local type, pairs, ipairs, next, tostring, select, error, setmetatable, getmetatable, rawget =
  type, pairs, ipairs, next, tostring, select, error, setmetatable, getmetatable, rawget
local loadstring, setfenv, xpcall, getinfo, collect = loadstring, setfenv, xpcall, debug.getinfo, collectgarbage
local sformat, sbyte, sgsub, sfind, smatch, ssub, sgmatch, srep = string.format, string.byte, string.gsub, string.find, string.match, string.sub, string.gmatch, string.rep
local sreverse, supper, tconcat, unpack, floor, huge = string.reverse, string.upper, table.concat, unpack, math.floor, math.huge
string.dump = nil

local function copy(t)
  local c = {}
  for k, v in pairs(t) do c[k] = v end
  return c
end

-- Tables made by bd.system are marked by this metatable, as the runtime
-- marks them by one of its own: a copy made with utils.deepcopy (which
-- keeps metatables) is a system too. bd.load results -> path as written.
local system_mark = { __usc = true }
local function is_system(t)
  return getmetatable(t) == system_mark
end
local loaded = setmetatable({}, { __mode = "k" })
local stack = {}

-- "FILE:LINE: " of the innermost usc code on the call stack from LEVEL on;
-- after a tail call there may be none: then the file being run, line 1.
local function usc_position(level)
  for l = level + 1, 60 do
    local info = getinfo(l, "Sl")
    if not info then break end
    if ssub(info.source, 1, 1) == "@" and info.currentline > 0 then
      return ssub(info.source, 2) .. ":" .. info.currentline .. ": "
    end
  end
  return stack[#stack] and stack[#stack] .. ":1: " or ""
end
-- Calls the library function F for one of the wrappers below: an error it
-- raises (which C Lua places at the wrapper, "usc-prelude:N:") is raised at
-- the innermost usc line instead; limits and other errors pass as they are.
local function lib_result(ok, ...)
  if ok then return ... end
  local e = ...
  if type(e) == "string" then
    local bare = sgsub(e, "^usc%-prelude:%d+: ", "")
    if bare ~= e then error(usc_position(1) .. bare, 0) end
  end
  error(e, 0)
end
local function lib_call(f, ...) return lib_result(pcall(f, ...)) end

-- The libraries as the runtime's LuaJIT 2.1 has them: without Lua 5.1's
-- string.gfind, table.setn and math.mod; with LuaJIT's table.move (Lua 5.3's),
-- table.new (loaded by the runtime; a size hint only) and the separator of
-- string.rep. Set on the tables themselves, which s:rep(...) also reaches
-- through the string metatable.
string.gfind, table.setn, math.mod = nil, nil, nil
function table.new() return {} end
local function move(a1, f, e, t, a2)
  a2 = a2 or a1
  if e >= f then
    if t > e or t <= f or a1 ~= a2 then
      for i = 0, e - f do a2[t + i] = a1[f + i] end
    else
      for i = e - f, 0, -1 do a2[t + i] = a1[f + i] end
    end
  end
  return a2
end
local function rep(s, n, sep)
  if sep == nil or sep == "" or n <= 1 then return srep(s, n) end
  return srep(s .. sep, n - 1) .. s
end
function table.move(...) return lib_call(move, ...) end
function string.rep(...) return lib_call(rep, ...) end

-- Lua 5.1 in wasm32 formats %d %i %o %u %x %X through a 32-bit long,
-- LuaJIT through 64 bits: a spec whose number is outside the long's range
-- (or negative, for the unsigned ones) is formatted here as LuaJIT does,
-- and so are %s and %q where they differ (string.format below).
local function digits(v, base, unsigned)
  -- v as hi * 2^32 + lo (exact below 2^63), the two's complement for unsigned
  v = v < 0 and -floor(-v) or floor(v)
  local negative = v < 0 and not unsigned
  if negative then v = -v end
  local hi = floor(v / 4294967296)
  local lo = v - hi * 4294967296
  if hi < 0 then hi = hi + 4294967296 end
  local out = {}
  repeat
    local r = (hi % base) * 4294967296 + lo
    hi, lo = floor(hi / base), floor(r / base)
    out[#out + 1] = ssub("0123456789abcdef", r % base + 1, r % base + 1)
  until hi == 0 and lo == 0
  return sreverse(tconcat(out)), negative
end
local function wide_int(flags, width, precision, conv, v)
  local s, negative = digits(v, conv == "o" and 8 or (conv == "x" or conv == "X") and 16 or 10, conv ~= "d" and conv ~= "i")
  if conv == "X" then s = supper(s) end
  if precision ~= "" then
    local p = tonumber(ssub(precision, 2)) or 0
    if #s < p then s = srep("0", p - #s) .. s end
  end
  local prefix = negative and "-" or ""
  if not negative and (conv == "d" or conv == "i") then
    prefix = sfind(flags, "+", 1, true) and "+" or sfind(flags, " ", 1, true) and " " or ""
  end
  if sfind(flags, "#", 1, true) then
    if conv == "x" then prefix = "0x" elseif conv == "X" then prefix = "0X"
    elseif conv == "o" and ssub(s, 1, 1) ~= "0" then s = "0" .. s end
  end
  local pad = (tonumber(width) or 0) - #prefix - #s
  if pad <= 0 then return prefix .. s end
  if sfind(flags, "-", 1, true) then return prefix .. s .. srep(" ", pad) end
  if sfind(flags, "0", 1, true) and precision == "" then return prefix .. srep("0", pad) .. s end
  return srep(" ", pad) .. prefix .. s
end
local format = string.format
-- %q as LuaJIT writes it: control characters as \ddd (the shortest form
-- unless a digit follows), where Lua 5.1 writes \r and \000 and the rest raw.
local function quoted(s)
  return '"' .. sgsub(s, '()([%z\1-\31"\\\127])', function(at, c)
    local b = sbyte(c)
    if c == '"' or c == "\\" or c == "\n" then return "\\" .. c end
    if b >= 100 or sfind(s, "^%d", at + 1) then return format("\\%03d", b) end
    return "\\" .. b
  end) .. '"'
end
-- The specs Lua 5.1 writes differently: integers beyond its long, %s of a
-- value that is no string or number (LuaJIT applies tostring), %q of a
-- string with control characters.
local function differs(conv, v)
  if conv == "s" then return type(v) ~= "string" and type(v) ~= "number" end
  if conv == "q" then return type(v) == "string" and sfind(v, "[%z\1-\9\11-\31\127]") ~= nil end
  if not sfind("diouxX", conv, 1, true) then return false end
  v = tonumber(v)
  if v == nil or v ~= v or v >= 9223372036854775808 or v < -9223372036854775808 then return false end
  if conv == "d" or conv == "i" then return v >= 2147483648 or v <= -2147483649 end
  return v >= 2147483648 or v <= -1
end
local function piece(spec, flags, width, precision, conv, v)
  if not differs(conv, v) then return format(spec, v) end
  if conv == "s" then return format(spec, tostring(v)) end
  if conv == "q" then return quoted(v) end
  return wide_int(flags, width, precision, conv, tonumber(v))
end
function string.format(fmt, ...)
  if type(fmt) ~= "string" then return lib_call(format, fmt, ...) end
  local args, i, slow = { ... }, 0, false
  for conv in sgmatch(fmt, "%%[-+ #0]*%d*%.?%d*([%a%%])") do
    if conv ~= "%" then
      i = i + 1
      if differs(conv, args[i]) then slow = true end
    end
  end
  if not slow then return lib_call(format, fmt, ...) end
  -- piece by piece: the text, then each spec with its argument
  local out, at, n = {}, 1, 0
  while true do
    local s, e, flags, width, precision, conv = sfind(fmt, "%%([-+ #0]*)(%d*)(%.?%d*)([%a%%])", at)
    if not s then break end
    out[#out + 1] = ssub(fmt, at, s - 1)
    if conv == "%" then
      out[#out + 1] = "%"
    else
      n = n + 1
      out[#out + 1] = lib_call(piece, ssub(fmt, s, e), flags, width, precision, conv, args[n])
    end
    at = e + 1
  end
  out[#out + 1] = ssub(fmt, at)
  return tconcat(out)
end
${USC_GUARD}
local results, order = {}, {}
local ser

-- utils: the runtime's own runtime/lua/utils.lua (HOST_UTILS, see
-- usc-utils.lua.ts), run with just what it uses.
local utils_chunk = loadstring(host_utils, "=utils")
setfenv(utils_chunk, {
  type = type, pairs = pairs, ipairs = ipairs, next = next, tostring = tostring, error = error, select = select,
  setmetatable = setmetatable, getmetatable = getmetatable, string = string, table = table,
})
local utils = utils_chunk()

local bd = {}
local make_env

local function serialize(t)
  local out = {}
  ser(t, out, {}, true, 0)
  return tconcat(out)
end

function bd.system(t)
  local problem = host_system(serialize(t), stack[#stack])
  if problem then error(problem, 0) end
  setmetatable(t, system_mark)
  return t
end

-- LuaJIT's string escapes that Lua 5.1 lacks (it would read "\x41" as
-- "x41"): \xXX and \u{XXX} become \ddd bytes, \z drops the blanks after
-- it, in the quoted strings of TEXT (comments and long strings are left as
-- they are, and so are the lines). A \z whose blanks span lines is refused.
local function utf8_escapes(code)
  if code < 0x80 then return sformat("\\%03d", code) end
  local bytes, limit = {}, 0x3f
  while code > limit do
    bytes[#bytes + 1] = 0x80 + code % 64
    code, limit = floor(code / 64), floor(limit / 2)
  end
  bytes[#bytes + 1] = (0xff - 2 * limit - 1) + code
  local out = {}
  for i = #bytes, 1, -1 do out[#out + 1] = sformat("\\%03d", bytes[i]) end
  return tconcat(out)
end
local function luajit_escapes(file, text)
  if not sfind(text, "\\[xzu]") then return text end
  local out, at, i, n = {}, 1, 1, #text
  local function line(pos) local _, k = sgsub(ssub(text, 1, pos), "\n", "") return k + 1 end
  while true do
    local s = sfind(text, "[%-%[\"']", i)
    if not s then break end
    local c = ssub(text, s, s)
    local level = c == "[" and smatch(text, "^%[(=*)%[", s) or c == "-" and smatch(text, "^%-%-%[(=*)%[", s)
    if level then
      local _, e = sfind(text, "]" .. level .. "]", s, true)
      i = (e or n) + 1
    elseif c == "-" then
      i = ssub(text, s + 1, s + 1) == "-" and (sfind(text, "\n", s, true) or n) + 1 or s + 1
    elseif c == "[" then
      i = s + 1
    else
      local j = s + 1
      while j <= n do
        local d = ssub(text, j, j)
        if d == c or d == "\n" then break end
        if d == "\\" then
          local e = ssub(text, j + 1, j + 1)
          local hex = e == "x" and smatch(text, "^%x%x", j + 2)
          local code = e == "u" and smatch(text, "^{(%x+)}", j + 2)
          if hex or code or e == "z" then
            out[#out + 1] = ssub(text, at, j - 1)
            if hex then
              out[#out + 1], at = sformat("\\%03d", tonumber(hex, 16)), j + 4
            elseif code then
              out[#out + 1], at = utf8_escapes(tonumber(code, 16)), j + 4 + #code
            else
              local _, blank = sfind(text, "^%s*", j + 2)
              if sfind(ssub(text, j + 2, blank), "\n", 1, true) then
                error(file .. ":" .. line(j) .. ": \\z across lines (LuaJIT) is not supported in usc files", 0)
              end
              at = blank + 1
            end
            j = at - 1
          else
            j = j + 1
          end
        end
        j = j + 1
      end
      i = j + 1
    end
  end
  out[#out + 1] = ssub(text, at)
  return tconcat(out)
end

-- A usc file is text: Lua 5.1's loadstring would also run bytecode (which
-- no verifier checks), so a chunk starting with ESC is refused here.
local function evaluate(file, text)
  if sbyte(text, 1) == 27 then error(file .. ":1: attempt to load a binary chunk (usc files are text)", 0) end
  local chunk, err = loadstring(luajit_escapes(file, text), "@" .. file)
  if not chunk then error(err, 0) end
  setfenv(chunk, make_env())
  stack[#stack + 1] = file
  host_running(file)
  local result = chunk()
  if type(result) ~= "table" or not is_system(result) then
    error(host_system(nil, file), 0)
  end
  stack[#stack] = nil
  if stack[#stack] then host_running(stack[#stack]) end
  if results[file] == nil then
    results[file] = result
    order[#order + 1] = file
  end
  return result
end

-- Loads PATH for the file on top of the stack. Errors carry POS ("FILE:LINE: "
-- of the calling Lua line, or "FILE: JPATH: " of a .json mount).
local load_file
load_file = function(path, pos)
  local answer = host_resolve(path, stack[#stack])
  if ssub(answer, 1, 1) == "E" then error(pos .. ssub(answer, 2), 0) end
  local resolved = ssub(answer, 2)
  for i = 1, #stack do
    if stack[i] == resolved then
      local chain = {}
      for j = 1, #stack do chain[#chain + 1] = stack[j] end
      chain[#chain + 1] = resolved
      error(pos .. "include cycle: " .. tconcat(chain, " -> "), 0)
    end
  end
  local result
  if sfind(resolved, "%.json$") then
    -- The JSON model and its mounts are read on the JavaScript side (which
    -- calls back into usc_read for .usc mounts), with this loading stack.
    local problem = host_json(resolved, tconcat(stack, "\n"))
    if problem then error(problem, 0) end
    result = setmetatable({}, system_mark)
  else
    result = evaluate(resolved, host_text(resolved))
  end
  loaded[result] = path
  return result
end

function bd.load(path)
  if type(path) ~= "string" then error(usc_position(1) .. "bd.load: expected a file name, got " .. type(path), 0) end
  -- The calling line, as error(msg, 2) would give it.
  return load_file(path, usc_position(1))
end

local function require_(name)
  if name == "blockdiagram" then return bd end
  if name == "utils" then return utils end
  error(usc_position(1) .. "module '" .. tostring(name) .. "' is not available in usc files (only 'blockdiagram' and 'utils')", 0)
end

local function print_(...)
  local n = select("#", ...)
  for i = 1, n do host_print(tostring((select(i, ...))), i < n and "more" or nil) end
  if n == 0 then host_print("", nil) end
end

-- The copies usc files get, made after usc-guard wrapped the functions.
local safe_string, safe_table, safe_math = copy(string), copy(table), copy(math)
-- The string metatable is shared by every file of the read (and by utils'
-- s:method calls): a usc file never gets it (nil, as in the runtime).
local function getmetatable_(v)
  if type(v) == "string" then return nil end
  return getmetatable(v)
end
-- pcall and xpcall for usc code: errors of the sandbox's limits are passed
-- on, so that a loop around pcall cannot outlive them. xpcall passes its
-- extra arguments on to f, as LuaJIT's does (Lua 5.1's drops them).
local raw_pcall, raw_xpcall = pcall, xpcall
local function pass_limits(ok, ...)
  if not ok then
    local e = ...
    if e == "not enough memory" or host_limited() then error(e, 0) end
  end
  return ok, ...
end
local function pcall_(f, ...) return pass_limits(raw_pcall(f, ...)) end
local function xpcall_(f, handler, ...)
  local n, args = select("#", ...), { ... }
  if n == 0 then return pass_limits(raw_xpcall(f, handler)) end
  return pass_limits(raw_xpcall(function() return f(unpack(args, 1, n)) end, handler))
end

local base = {
  assert = assert, error = error, ipairs = ipairs, next = next, pairs = pairs, pcall = pcall_,
  print = print_, select = select, tonumber = tonumber, tostring = tostring, type = type,
  unpack = unpack, xpcall = xpcall_, setmetatable = setmetatable,
  getmetatable = getmetatable_, rawequal = rawequal, rawget = rawget, rawset = rawset,
  bd = bd, require = require_,
}
make_env = function()
  local env = copy(base)
  env.string, env.table, env.math = copy(safe_string), copy(safe_table), copy(safe_math)
  return env
end

-- Serializer: JSON text of a Lua value. Sequences 1..n are arrays, tables
-- with string keys objects; anything else is passed on tagged ($mixed,
-- $number, $type, $load) for JavaScript to accept or report by path.
local escapes = { ['"'] = '\\"', ["\\"] = "\\\\", ["\n"] = "\\n", ["\r"] = "\\r", ["\t"] = "\\t" }
local function esc(s)
  return '"' .. sgsub(s, '[%c"\\]', function(c) return escapes[c] or sformat("\\u%04x", sbyte(c)) end) .. '"'
end

ser = function(v, out, visiting, top, depth)
  local tv = type(v)
  if tv == "string" then
    out[#out + 1] = esc(v)
  elseif tv == "number" then
    if v ~= v then out[#out + 1] = '{"$number":"NaN"}'
    elseif v == huge then out[#out + 1] = '{"$number":"Infinity"}'
    elseif v == -huge then out[#out + 1] = '{"$number":"-Infinity"}'
    else out[#out + 1] = sformat("%.17g", v) end
  elseif tv == "boolean" then
    out[#out + 1] = v and "true" or "false"
  elseif tv == "table" then
    local l = not top and loaded[v]
    if l then
      out[#out + 1] = '{"$load":' .. esc(l) .. "}"
      return
    end
    if visiting[v] then out[#out + 1] = '{"$type":"cycle"}' return end
    if depth >= SERIALIZED_NESTING then out[#out + 1] = '{"$type":"deep"}' return end
    depth = depth + 1
    visiting[v] = true
    local n, count, strings = #v, 0, true
    for k in next, v do
      count = count + 1
      if type(k) ~= "string" then strings = false end
    end
    if count == 0 then
      out[#out + 1] = "{}"
    elseif n == count and rawget(v, 1) ~= nil then
      out[#out + 1] = "["
      for i = 1, n do
        if i > 1 then out[#out + 1] = "," end
        ser(v[i], out, visiting, false, depth)
      end
      out[#out + 1] = "]"
    elseif strings then
      out[#out + 1] = "{"
      local first = true
      for k, x in next, v do
        if not first then out[#out + 1] = "," end
        first = false
        out[#out + 1] = esc(k) .. ":"
        ser(x, out, visiting, false, depth)
      end
      out[#out + 1] = "}"
    else
      out[#out + 1] = '{"$mixed":['
      local first = true
      for k, x in next, v do
        if not first then out[#out + 1] = "," end
        first = false
        out[#out + 1] = "["
        if type(k) == "string" or type(k) == "number" then ser(k, out, visiting, false, depth)
        else out[#out + 1] = '{"$type":' .. esc(type(k)) .. "}" end
        out[#out + 1] = ","
        ser(x, out, visiting, false, depth)
        out[#out + 1] = "]"
      end
      out[#out + 1] = "]}"
    end
    visiting[v] = nil
  else
    out[#out + 1] = '{"$type":' .. esc(tv) .. "}"
  end
end

-- The step limit's error (raised by the count hook, which calls this): at
-- the innermost usc line, also when the hook fired in the prelude or utils.
function usc_step_limit(message)
  return usc_position(1) .. message
end

-- Message handler: give errors without a position (error({}), errors from
-- C code) the file and line of the innermost usc code.
local function where(msg)
  if type(msg) ~= "string" then msg = "error object is a " .. type(msg) .. " value" end
  -- the memory limit, passed on by pcall_: kept as it is for usc_read
  if msg == "not enough memory" then return msg end
  if sfind(msg, "^[^\n]-:%d+: ") or sfind(msg, "^[^\n]-: %$[^\n]-: ") then return msg end
  return usc_position(1) .. msg
end

-- Runs the file ROOT with CHAIN (the files loading it, newline-separated,
-- outermost first) as the loading stack; "J" .. JSON { file = system, ... }
-- of every file run so far, or "E" .. the error line, or "M" .. the file
-- that ran out of memory. Re-entered for .usc mounts of JSON models.
function usc_read(root, chain)
  local outer = stack
  stack = {}
  for f in sgmatch(chain or "", "[^\n]+") do stack[#stack + 1] = f end
  local ok, err = xpcall(function() evaluate(root, host_text(root)) end, where)
  local failed_in = stack[#stack] or root
  stack = outer
  if not ok then
    collect()
    if err == "not enough memory" then return "M" .. failed_in end
    return "E" .. tostring(err)
  end
  local out = { "{" }
  for i, file in ipairs(order) do
    if i > 1 then out[#out + 1] = "," end
    out[#out + 1] = esc(file) .. ":"
    ser(results[file], out, {}, true, 0)
  end
  out[#out + 1] = "}"
  return "J" .. tconcat(out)
end
`;
