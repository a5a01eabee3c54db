// The cost guard of the usc sandbox (Lua, spliced into usc-prelude.lua.ts
// where the prelude's locals usc_position, lib_call and host_charge exist).
// Library functions run in C, where the count hook sees no instruction: a
// loop of s:upper() on 8 MB, or one pattern that backtracks, would run for
// minutes inside a step limit of a fraction of a second. Each wrapped call
// therefore charges the steps its C work is worth (one step a byte read or
// written, a pattern's worst case / PATTERN_DIVISOR) before or after the
// call, and refuses a pattern whose worst case alone could run for seconds.
// The wrappers are set on the string and table tables themselves: s:find
// reaches string through the string metatable, and the copies usc files
// get (string.find(s, p)) are made afterwards.
export const USC_GUARD = String.raw`
-- Work below this is paid for by the wrapper's own instructions.
local CHARGE_MIN = 1024
local PATTERN_DIVISOR = 100
local PATTERN_REFUSED = 1e8
local function charge(n)
  if n >= CHARGE_MIN then host_charge(n) end
end
local function size(v)
  return type(v) == "string" and #v or 0
end
local function charged(r, ...)
  charge(size(r))
  return r, ...
end

-- The worst case of matching PATTERN on a subject of N bytes (lstrlib's
-- backtracking matcher): every start position (one when anchored), times
-- the pattern's length, times N for every item that can backtrack over the
-- subject: a repetition (* + -) with more pattern after it, %b (a scan to
-- the closing character), a back reference %1-%9. A last repetition scans
-- once, N in all.
local function pattern_cost(n, pattern, anchorable)
  local m, i, k, last_rep = #pattern, 1, 0, false
  local anchored = anchorable and ssub(pattern, 1, 1) == "^"
  if anchored then i = 2 end
  while i <= m do
    local c = ssub(pattern, i, i)
    local single = true
    if c == "%" then
      local e = ssub(pattern, i + 1, i + 1)
      if e == "b" then
        k, single, i = k + 1, false, i + 4
      elseif e == "f" then
        single, i = false, (sfind(pattern, "]", i + 4, true) or m) + 1
      elseif sfind(e, "^%d") then
        k, single, i = k + 1, false, i + 2
      else
        i = i + 2
      end
    elseif c == "[" then
      local j = i + 1
      if ssub(pattern, j, j) == "^" then j = j + 1 end
      repeat
        if ssub(pattern, j, j) == "%" then j = j + 1 end
        j = j + 1
      until j > m or ssub(pattern, j, j) == "]"
      i = j + 1
    elseif c == "(" or c == ")" then
      single, i = false, i + 1
    elseif c == "$" and i == m then
      single, i = false, i + 1
    else
      i = i + 1
    end
    if last_rep and (single or c ~= ")") then k, last_rep = k + 1, false end
    local q = ssub(pattern, i, i)
    if single and (q == "*" or q == "+" or q == "-") then
      last_rep, i = true, i + 1
    elseif single and q == "?" then
      i = i + 1
    end
  end
  return (anchored and 1 or n + 1) * (m + 1) * (n + 1) ^ k + n
end

local function guard_pattern(name, anchorable)
  local f = string[name]
  string[name] = function(s, pattern, init, plain)
    if type(s) == "string" and type(pattern) == "string" then
      local cost
      if name == "find" and (plain or not sfind(pattern, "[%^%$%*%+%?%.%(%)%[%]%%%-]")) then
        cost = (#s + 1) * (#pattern + 1) -- a plain search compares the pattern at every position
      else
        cost = pattern_cost(#s, pattern, anchorable)
      end
      if cost > PATTERN_REFUSED then
        error(usc_position(1) .. "string." .. name .. ": pattern too costly for the usc sandbox (" .. #s .. " bytes, pattern '" .. pattern .. "')", 0)
      end
      charge(#s + cost / PATTERN_DIVISOR)
    end
    if name == "gsub" then return charged(lib_call(f, s, pattern, init, plain)) end
    return lib_call(f, s, pattern, init, plain)
  end
end
guard_pattern("find", true)
guard_pattern("match", true)
guard_pattern("gsub", true)
guard_pattern("gmatch", false)

-- Functions that read the subject whole and write a result of its size.
for _, name in ipairs({ "upper", "lower", "reverse" }) do
  local f = string[name]
  string[name] = function(s, ...)
    charge(size(s))
    return charged(lib_call(f, s, ...))
  end
end
-- Functions whose work is the result they write.
for _, name in ipairs({ "sub", "format", "char" }) do
  local f = string[name]
  string[name] = function(...) return charged(lib_call(f, ...)) end
end
-- string.rep's result (or its loop, for an empty string) is paid for before
-- it is made: a step limit rather than a gigabyte.
do
  local f = string.rep
  string.rep = function(s, n, sep)
    local count = tonumber(n)
    if count and count > 0 then charge(count * (size(s) + size(sep) + 1)) end
    return lib_call(f, s, n, sep)
  end
end
do
  local concat, insert, remove, sort = table.concat, table.insert, table.remove, table.sort
  table.concat = function(t, sep, i, j)
    if type(t) == "table" then charge((tonumber(j) or #t) - (tonumber(i) or 1) + 1) end
    return charged(lib_call(concat, t, sep, i, j))
  end
  -- insert and remove at a position move every element after it
  table.insert = function(t, ...)
    if type(t) == "table" and select("#", ...) >= 2 then charge(#t) end
    return lib_call(insert, t, ...)
  end
  table.remove = function(t, ...)
    if type(t) == "table" and select("#", ...) >= 1 then charge(#t) end
    return lib_call(remove, t, ...)
  end
  table.sort = function(t, ...)
    if type(t) == "table" then
      local n = #t
      charge(n * (1 + floor(math.log(n + 1) / math.log(2))))
    end
    return lib_call(sort, t, ...)
  end
end
`;
