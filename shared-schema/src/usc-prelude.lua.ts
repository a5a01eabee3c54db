// The Lua side of the sandboxed usc reader (see usc-reader.ts): the
// environment a .usc file runs in, `bd` and `utils`, and the serializer that
// hands the returned system to JavaScript as JSON. Kept to what Lua 5.1,
// LuaJIT and Lua 5.4 share, plus 5.4's `math.type` where present.
export const USC_PRELUDE = String.raw`
local host_resolve, host_text, host_print, host_system, host_json, host_limited, host_utils =
  HOST_RESOLVE, HOST_TEXT, HOST_PRINT, HOST_SYSTEM, HOST_JSON, HOST_LIMITED, HOST_UTILS
HOST_RESOLVE, HOST_TEXT, HOST_PRINT, HOST_SYSTEM, HOST_JSON, HOST_LIMITED, HOST_UTILS = nil, nil, nil, nil, nil, nil, nil
local type, pairs, ipairs, next, tostring, select, error, setmetatable, getmetatable, rawget =
  type, pairs, ipairs, next, tostring, select, error, setmetatable, getmetatable, rawget
local load, xpcall, getinfo, collect = load, xpcall, debug.getinfo, collectgarbage
local sformat, sbyte, sgsub, sfind, ssub, sgmatch = string.format, string.byte, string.gsub, string.find, string.sub, string.gmatch
local tconcat, mtype, huge = table.concat, math.type, math.huge
string.dump = nil

local function copy(t)
  local c = {}
  for k, v in pairs(t) do c[k] = v end
  return c
end

-- tostring as Lua 5.1 and LuaJIT write numbers ("%.14g": 5 not 5.0), so
-- names a file builds with tostring() match the runtime's. (The ..
-- operator still writes Lua 5.4 floats as 5.0: see README.md.)
local raw_tostring = tostring
local function tostring51(v)
  if type(v) ~= "number" then return raw_tostring(v) end
  if v ~= v then return "nan" end
  if v == huge then return "inf" end
  if v == -huge then return "-inf" end
  return sformat("%.14g", v)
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
local results, order = {}, {}
local ser

-- utils: the runtime's own runtime/lua/utils.lua (HOST_UTILS, see
-- usc-utils.lua.ts), run with just what it uses; tostring as Lua 5.1's.
local utils = load(host_utils, "=utils", "t", {
  type = type, pairs = pairs, ipairs = ipairs, next = next, tostring = tostring51,
  setmetatable = setmetatable, getmetatable = getmetatable, string = string, table = table,
})()

local bd = {}
local make_env

local function serialize(t)
  local out = {}
  ser(t, out, {}, true)
  return tconcat(out)
end

function bd.system(t)
  local problem = host_system(serialize(t), stack[#stack])
  if problem then error(problem, 0) end
  setmetatable(t, system_mark)
  return t
end

local function evaluate(file, text)
  local chunk, err = load(text, "@" .. file, "t", make_env())
  if not chunk then error(err, 0) end
  stack[#stack + 1] = file
  local result = chunk()
  if type(result) ~= "table" or not is_system(result) then
    error(host_system(nil, file), 0)
  end
  stack[#stack] = nil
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
  local parts = {}
  for i = 1, select("#", ...) do parts[i] = tostring51((select(i, ...))) end
  host_print(tconcat(parts, "\t"))
end

local safe_string, safe_table, safe_math = copy(string), copy(table), copy(math)
-- Pattern matching runs in C, where the step limit cannot count: refuse
-- subjects and patterns whose backtracking could run for minutes (about
-- #s ^ (repetitions + 1) steps). Set on the string table itself, which is
-- also what s:find(...) reaches through the string metatable.
for _, name in ipairs({ "find", "match", "gmatch", "gsub" }) do
  local f = string[name]
  string[name] = function(s, pattern, init, plain)
    if type(s) == "string" and type(pattern) == "string" and not (name == "find" and plain) then
      local _, repetitions = sgsub(sgsub(pattern, "%%.", ""), "[%*%+%-%?]", "")
      if #s > 1 and (#s) ^ (repetitions + 1) > 1e9 then
        error(usc_position(1) .. "string." .. name .. ": pattern too costly for the usc sandbox (" .. #s .. " bytes, " .. repetitions .. " repetitions)", 0)
      end
    end
    return f(s, pattern, init, plain)
  end
end
-- pcall and xpcall for usc code: errors of the sandbox's limits are passed
-- on, so that a loop around pcall cannot outlive them.
local raw_pcall, raw_xpcall, pack, unpack_ = pcall, xpcall, table.pack, table.unpack
local function pass_limits(r)
  if not r[1] and (r[2] == "not enough memory" or host_limited()) then error(r[2], 0) end
  return unpack_(r, 1, r.n)
end
local function pcall_(f, ...) return pass_limits(pack(raw_pcall(f, ...))) end
local function xpcall_(f, handler, ...) return pass_limits(pack(raw_xpcall(f, handler, ...))) end

local base = {
  assert = assert, error = error, ipairs = ipairs, next = next, pairs = pairs, pcall = pcall_,
  print = print_, select = select, tonumber = tonumber, tostring = tostring51, type = type,
  unpack = table.unpack or unpack, xpcall = xpcall, setmetatable = setmetatable,
  getmetatable = getmetatable, rawequal = rawequal, rawget = rawget, rawset = rawset,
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

ser = function(v, out, visiting, top)
  local tv = type(v)
  if tv == "string" then
    out[#out + 1] = esc(v)
  elseif tv == "number" then
    if v ~= v then out[#out + 1] = '{"$number":"NaN"}'
    elseif v == huge then out[#out + 1] = '{"$number":"Infinity"}'
    elseif v == -huge then out[#out + 1] = '{"$number":"-Infinity"}'
    elseif mtype and mtype(v) == "integer" then out[#out + 1] = sformat("%d", v)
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
        ser(v[i], out, visiting)
      end
      out[#out + 1] = "]"
    elseif strings then
      out[#out + 1] = "{"
      local first = true
      for k, x in next, v do
        if not first then out[#out + 1] = "," end
        first = false
        out[#out + 1] = esc(k) .. ":"
        ser(x, out, visiting)
      end
      out[#out + 1] = "}"
    else
      out[#out + 1] = '{"$mixed":['
      local first = true
      for k, x in next, v do
        if not first then out[#out + 1] = "," end
        first = false
        out[#out + 1] = "["
        if type(k) == "string" or type(k) == "number" then ser(k, out, visiting)
        else out[#out + 1] = '{"$type":' .. esc(type(k)) .. "}" end
        out[#out + 1] = ","
        ser(x, out, visiting)
        out[#out + 1] = "]"
      end
      out[#out + 1] = "]}"
    end
    visiting[v] = nil
  else
    out[#out + 1] = '{"$type":' .. esc(tv) .. "}"
  end
end

-- Message handler: give errors without a position (error({}), errors from
-- C code) the file and line of the innermost usc code.
local function where(msg)
  if type(msg) ~= "string" then msg = "error object is a " .. type(msg) .. " value" end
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
    ser(results[file], out, {}, true)
  end
  out[#out + 1] = "}"
  return "J" .. tconcat(out)
end
`;
