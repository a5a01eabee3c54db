-- Canonical JSON writer: sorted keys, numbers as JavaScript's String(n),
-- strings as JSON.stringify, no whitespace (composition.md section 6).

local M = {}

-- The JSON null value (Lua has no nil inside tables). Shared with json_read.
M.null = setmetatable({}, { __tostring = function() return "null" end })

-- A value's type name in messages: Lua's type(), "null" for JSON null.
function M.typename(v)
	if v == M.null then return "null" end
	return type(v)
end

local floor, huge = math.floor, math.huge
local sfmt, byte, concat, find, gsub = string.format, string.byte, table.concat, string.find, string.gsub

-- The decimal digit string d plus delta (+1 or -1) in its last place, and
-- the exponent shift (1 when a carry adds a digit); nil when a borrow
-- would leave a leading zero.
local function step_digits(d, delta)
	local digits = {}
	for j = 1, #d do digits[j] = byte(d, j) - 48 end
	local i = #d
	while i >= 1 do
		digits[i] = digits[i] + delta
		if digits[i] == 10 then digits[i] = 0; i = i - 1
		elseif digits[i] == -1 then digits[i] = 9; i = i - 1
		else break end
	end
	if i == 0 then
		if delta < 0 then return nil end
		table.insert(digits, 1, 1)
		digits[#digits] = nil
		return concat(digits), 1
	end
	if digits[1] == 0 then return nil end
	return concat(digits), 0
end

-- Digits and decimal exponent of the shortest decimal that reads back as x
-- (x finite, > 0): x = 0.DIGITS * 10^n, as ECMAScript's Number::toString
-- requires: the fewest digits k, then the k-digit decimal nearest to x,
-- ties to an even digit. The rounding is done here from the exact expansion
-- (%.40e is exact in Lua 5.1 and LuaJIT, but they round ties differently);
-- when the nearest k-digit decimal does not read back (the rounding
-- interval of a power of two is narrower below), its neighbour may.
local function shortest(x)
	local mant, exp = sfmt("%.40e", x):match("^([%d%.]+)e([-+]%d+)$")
	local all = mant:gsub("%.", "")
	exp = tonumber(exp)
	local function reads_back(d, e)
		return tonumber(d:sub(1, 1) .. "." .. d:sub(2) .. "e" .. e) == x
	end
	for k = 1, 17 do
		local head = all:sub(1, k)
		local next_digit = tonumber(all:sub(k + 1, k + 1))
		local up = next_digit > 5 or (next_digit == 5 and (all:sub(k + 2):find("[1-9]")
			or tonumber(head:sub(-1)) % 2 == 1))
		local e = exp
		if up then
			local shift
			head, shift = step_digits(head, 1)
			e = e + shift
		end
		if reads_back(head, e) or k == 17 then
			return (head:gsub("0+$", "")), e + 1
		end
		for _, delta in ipairs({ up and -1 or 1, up and 1 or -1 }) do
			local d, shift = step_digits(head, delta)
			if d and #d == k and reads_back(d, e + shift) then
				return (d:gsub("0+$", "")), e + shift + 1
			end
		end
	end
end

-- The text of a finite, non-integer (or huge) x, as M.number.
local function shortest_text(x)
	local sign = ""
	if x < 0 then sign, x = "-", -x end
	local d, n = shortest(x)
	local k = #d
	if k <= n and n <= 21 then
		return sign .. d .. string.rep("0", n - k)
	elseif 0 < n and n <= 21 then
		return sign .. d:sub(1, n) .. "." .. d:sub(n + 1)
	elseif -6 < n and n <= 0 then
		return sign .. "0." .. string.rep("0", -n) .. d
	end
	local e = n - 1
	local es = e < 0 and ("-" .. -e) or ("+" .. e)
	if k == 1 then return sign .. d .. "e" .. es end
	return sign .. d:sub(1, 1) .. "." .. d:sub(2) .. "e" .. es
end


-- The same values come back again and again (a file mounted many times):
-- the digit search is done once per value.
shortest_text = require("utils").memoize(shortest_text, 4096)

-- Formats a number as JavaScript's Number.prototype.toString does.
-- Raises an error for NaN and infinities (they have no JSON form).
function M.number(x)
	if x ~= x or x == huge or x == -huge then
		error("invalid number (NaN or infinity)", 0)
	end
	if x == 0 then return "0" end
	if x == floor(x) and x < 2 ^ 53 and x > -2 ^ 53 then -- exact: plain digits
		return sfmt("%.0f", x)
	end
	return shortest_text(x)
end

local escapes = { ['"'] = '\\"', ["\\"] = "\\\\", ["\b"] = "\\b",
	["\f"] = "\\f", ["\n"] = "\\n", ["\r"] = "\\r", ["\t"] = "\\t" }

-- The JSON.stringify escape of one character.
local function escape_char(c)
	return escapes[c] or sfmt("\\u%04x", byte(c))
end

-- True when s is well-formed UTF-8 (no surrogates, no overlongs).
function M.valid_utf8(s)
	if not s:find("[\128-\255]") then return true end
	local i, n = 1, #s
	while i <= n do
		local c = byte(s, i)
		local len, min
		if c < 0x80 then len, min = 1, 0
		elseif c >= 0xC2 and c <= 0xDF then len, min = 2, 0x80
		elseif c >= 0xE0 and c <= 0xEF then len, min = 3, 0x800
		elseif c >= 0xF0 and c <= 0xF4 then len, min = 4, 0x10000
		else return false end
		local cp = len == 1 and c or (c % (2 ^ (7 - len)))
		for j = i + 1, i + len - 1 do
			local cc = byte(s, j)
			if not cc or cc < 0x80 or cc > 0xBF then return false end
			cp = cp * 64 + (cc - 0x80)
		end
		if cp < min or cp > 0x10FFFF or (cp >= 0xD800 and cp <= 0xDFFF) then
			return false
		end
		i = i + len
	end
	return true
end

-- The escape of one character matched by NEEDS_ESCAPE (DEL stays).
local function escape_match(c)
	if byte(c) == 127 then return c end
	return escape_char(c)
end

local NEEDS_ESCAPE = '[%c"\\]'

-- The JSON.stringify quoting of s (valid UTF-8), without its quotes.
local function quoted_body(s)
	if not find(s, NEEDS_ESCAPE) then return s end
	return (gsub(s, NEEDS_ESCAPE, escape_match))
end

-- Quotes a string as JSON.stringify does. Raises on invalid UTF-8.
function M.string(s)
	if not M.valid_utf8(s) then error("invalid UTF-8 in string", 0) end
	return '"' .. quoted_body(s) .. '"'
end

-- How a Lua table maps to JSON: "array" (keys exactly 1..n, n >= 1),
-- "object" (only string keys, or empty), or nil (anything else). When
-- keys is given, an object's keys are put in keys[1..count] (unsorted) and
-- count is returned too.
local function classify(t, keys)
	local n, strings, count = #t, true, 0
	for k in pairs(t) do
		count = count + 1
		if type(k) ~= "string" then strings = false elseif keys then keys[count] = k end
	end
	if count == 0 or strings then return "object", count end
	if n == count then
		for i = 1, n do
			if t[i] == nil then return nil end
		end
		return "array"
	end
	return nil
end

function M.table_kind(t)
	return (classify(t, nil))
end

-- The encoding state: buf (the pieces of the text not yet joined), n
-- (their number), chunks (the text so far, joined a few thousand pieces at
-- a time: a buffer of every piece of a large model would be several times
-- its size),
-- root and keys[1..depth], the item path of the value being encoded
-- (array indexes as "[i]", object keys as ".k"), which is only put
-- together for an error message.
local function fail(cx, problem)
	local parts = { cx.root }
	for i = 1, cx.depth do
		local k = cx.keys[i]
		parts[#parts + 1] = type(k) == "number" and ("[" .. k .. "]") or ("." .. k)
	end
	error(concat(parts) .. ": " .. problem, 0)
end

-- Appends the quoted string s; raises on invalid UTF-8. The quotes and
-- the text go in as pieces of their own (no new string for most).
-- Joins the pieces in buf into one chunk.
local function flush(cx)
	cx.chunks[#cx.chunks + 1] = concat(cx.buf, "", 1, cx.n)
	cx.n = 0
end

local function put_string(cx, s)
	-- plain ASCII without anything to escape (nearly all) is taken as is
	if find(s, '[%c"\\\128-\255]') then
		if not M.valid_utf8(s) then fail(cx, "invalid UTF-8 in string") end
		s = quoted_body(s)
	end
	local buf, n = cx.buf, cx.n
	buf[n + 1], buf[n + 2], buf[n + 3] = '"', s, '"'
	cx.n = n + 3
	if n > 4096 then flush(cx) end
end

local function put(cx, piece)
	local n = cx.n + 1
	cx.buf[n] = piece
	cx.n = n
	if n > 4096 then flush(cx) end
end

local encode

-- Appends member k of the object v (after a comma unless first).
local function put_member(cx, v, k, first, depth)
	if not first then put(cx, ",") end
	cx.depth = depth - 1 -- a bad key is reported at its object
	put_string(cx, k)
	put(cx, ":")
	cx.depth = depth
	cx.keys[depth] = k
	encode(v[k], cx)
end

-- Appends the encoding of v.
function encode(v, cx)
	local t = type(v)
	if t == "string" then
		put_string(cx, v)
	elseif t == "number" then
		if v ~= v or v == huge or v == -huge then fail(cx, "invalid number (NaN or infinity)") end
		put(cx, M.number(v))
	elseif t == "boolean" then
		put(cx, v and "true" or "false")
	elseif v == M.null then
		put(cx, "null")
	elseif t == "table" then
		local depth = cx.depth + 1
		-- one list of keys per depth, reused: no new table per object
		local keys = cx.scratch[depth]
		if not keys then keys = {}; cx.scratch[depth] = keys end
		local kind, count = classify(v, keys)
		if kind == "array" then
			put(cx, "[")
			for i = 1, #v do
				if i > 1 then put(cx, ",") end
				cx.depth = depth
				cx.keys[depth] = i
				encode(v[i], cx)
			end
			put(cx, "]")
		elseif kind == "object" then
			put(cx, "{")
			for i = #keys, count + 1, -1 do keys[i] = nil end
			if count > 1 then table.sort(keys) end
			for i = 1, count do put_member(cx, v, keys[i], i == 1, depth) end
			put(cx, "}")
		else
			fail(cx, "invalid value: a table must be a list (keys 1..n) or have only string keys")
		end
		cx.depth = depth - 1
	else
		fail(cx, "invalid value of type " .. t)
	end
end

-- Canonical JSON of v (no final newline), then the text tail if given.
-- Raises "PATH: problem" on a value that has no JSON form; PATH starts
-- with `root` (default "$").
function M.encode(v, root, tail)
	local cx = { buf = {}, n = 0, chunks = {}, root = root or "$", keys = {}, depth = 0, scratch = {} }
	encode(v, cx)
	if tail then put(cx, tail) end
	if #cx.chunks == 0 then return concat(cx.buf, "", 1, cx.n) end
	flush(cx)
	return concat(cx.chunks)
end

return M
