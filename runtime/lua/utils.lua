-- Helpers usc files may require("utils") for: the pure functions of
-- microblx's uutils library under its names and with its behaviour
-- (docs/composition-rules.md section 1 lists them), and a few of our own
-- (memoize, sorted_keys, strip). The editor's sandbox runs this same file;
-- the runtime adds the I/O helpers (utils_io.lua) for usc files.
--
-- Where uutils walks a table with pairs (whose order differs between Lua
-- implementations), these walk the list part first, in order, then the
-- other keys sorted (numbers, then strings, then the rest), so the runtime
-- and the editor compute the same results.
local M = {}

-- Raises "bad argument #i to 'utils.name' (kind expected, got T)" at the
-- line of the usc file that called the helper, not in this file. kind is
-- a type name, or several joined by " or " ("table or nil").
local function check(v, i, name, kind)
	local tv = type(v)
	if tv == kind then return v end -- the one kind named (most calls), without a pattern walk
	for k in kind:gmatch("[%a]+") do
		if k == tv then return v end
	end
	error("bad argument #" .. i .. " to 'utils." .. name .. "' (" .. kind .. " expected, got " .. tv .. ")", 3)
end

-- Sort rank of a key's type: numbers, strings, then everything else.
local RANK = { number = 1, string = 2, boolean = 3 }

local function key_before(a, b)
	local ta, tb = type(a), type(b)
	local ra, rb = RANK[ta] or 4, RANK[tb] or 4
	if ra ~= rb then return ra < rb end
	if ra == 1 or ra == 2 then return a < b end
	if ra == 3 then return (not a) and b end
	return tostring(a) < tostring(b)
end

-- The keys of t outside its list part (1..n of ipairs), sorted, and n.
local function other_keys(t)
	local n = 0
	for i in ipairs(t) do n = i end
	local keys = {}
	for k in pairs(t) do
		if not (type(k) == "number" and k >= 1 and k <= n and k % 1 == 0) then keys[#keys + 1] = k end
	end
	table.sort(keys, key_before)
	return keys, n
end

-- Calls fn(v, k) for every entry of t: the list part in order, then the
-- other keys sorted. fn returning true stops the walk.
local function each(t, fn)
	local keys, n = other_keys(t)
	for i = 1, n do
		if fn(t[i], i) then return end
	end
	for _, k in ipairs(keys) do
		if fn(t[k], k) then return end
	end
end

-- A deep copy of v: tables are copied recursively, shared and cyclic
-- references stay shared in the copy, metatables are kept (so a copied
-- bd.system is still a system). Never fails.
function M.deepcopy(v, seen)
	if type(v) ~= "table" then return v end
	seen = seen or {}
	if seen[v] then return seen[v] end
	local copy = {}
	seen[v] = copy
	for k, x in pairs(v) do
		copy[M.deepcopy(k, seen)] = M.deepcopy(x, seen)
	end
	return setmetatable(copy, getmetatable(v))
end

-- f with its results remembered for string and number arguments (f must
-- be a pure function of one argument); at most `bound` of them (default
-- 8192), then it starts afresh. Other arguments are passed through.
function M.memoize(f, bound)
	bound = bound or 8192
	local known, n = {}, 0
	return function(x)
		local tx = type(x)
		if (tx ~= "string" and tx ~= "number") or x ~= x then return f(x) end
		local v = known[x]
		if v == nil then
			if n >= bound then known, n = {}, 0 end
			v = f(x)
			known[x], n = v, n + 1
		end
		return v
	end
end

-- The keys of t, sorted (all of one comparable type: strings or numbers).
function M.sorted_keys(t)
	check(t, 1, "sorted_keys", "table")
	local keys, n = {}, 0
	for k in pairs(t) do n = n + 1; keys[n] = k end
	if n > 1 then table.sort(keys) end
	return keys
end

-- A list of num deep copies of val.
function M.fill(val, num)
	check(num, 2, "fill", "number")
	local r = {}
	for i = 1, num do r[i] = M.deepcopy(val) end
	return r
end

-- Number of entries of x (list part and keys alike).
function M.num_elem(x)
	check(x, 1, "num_elem", "table")
	local n = 0
	for _ in pairs(x) do n = n + 1 end
	return n
end

-- The text of a string value in tab2str: newlines written as \n, in double
-- quotes (inner double quotes escaped), or in single quotes when double
-- quotes are its only quote characters.
local function quoted(s)
	s = s:gsub("\n", "\\n")
	if s:find('"', 1, true) and not s:find("'", 1, true) then return "'" .. s .. "'" end
	return '"' .. s:gsub('"', '\\"') .. '"'
end

-- v written as a Lua table constructor: the list part as values, then the
-- other keys as k=v (identifiers bare, other keys in brackets), joined by
-- commas without spaces: {1,2,foo="bar"}. Values that are no table give
-- tostring(v). A table met again inside itself is written {<cycle>}.
function M.tab2str(v, path)
	if type(v) ~= "table" then return tostring(v) end
	path = path or {}
	if path[v] then return "{<cycle>}" end
	path[v] = true
	local function value(x)
		if type(x) == "string" then return quoted(x) end
		if type(x) == "table" then return M.tab2str(x, path) end
		return tostring(x)
	end
	local parts = {}
	local keys, n = other_keys(v)
	for i = 1, n do parts[i] = value(v[i]) end
	for _, k in ipairs(keys) do
		local ks = (type(k) == "string" and k:match("^[%a_][%w_]*$")) and k or ("[" .. value(k) .. "]")
		parts[#parts + 1] = ks .. "=" .. value(v[k])
	end
	path[v] = nil
	return "{" .. table.concat(parts, ",") .. "}"
end

-- a merged into a deep copy of b, recursively where both hold a table
-- under one key; where both hold another value, a's wins (a table of a
-- met again inside itself is set, not merged).
function M.table_merge(a, b)
	check(a, 1, "table_merge", "table")
	check(b, 2, "table_merge", "table")
	local path = {}
	local function merge(x, into)
		path[x] = true
		for k, v in pairs(x) do
			if type(v) == "table" and type(into[k]) == "table" and not path[v] then
				into[k] = merge(v, into[k])
			else
				into[k] = v
			end
		end
		path[x] = nil
		return into
	end
	return merge(a, M.deepcopy(b))
end

-- Whether t1 and t2 are equal, tables compared key by key recursively (and
-- by their length); when not, also where the first difference is (a path
-- of .key steps) and what it is. A pair of tables met again inside
-- itself counts as equal there (uutils: endless recursion).
function M.table_cmp(t1, t2)
	local open = {} -- x -> { y = true }: pairs being compared (cycles)
	local function cmp(x, y, at)
		local tx, ty = type(x), type(y)
		if tx ~= "table" and ty ~= "table" then
			if x == y then return true end
			return false, at .. " values differ: " .. tostring(x) .. " != " .. tostring(y)
		end
		if tx ~= ty then return false, at .. " differ in type: " .. tx .. " vs " .. ty end
		if #x ~= #y then return false, at .. " tables differ in length: " .. #x .. " vs " .. #y end
		if open[x] and open[x][y] then return true end
		open[x] = open[x] or {}
		open[x][y] = true
		local ok, why = true, nil
		each(x, function(_, k)
			ok, why = cmp(x[k], y[k], at .. "." .. tostring(k))
			return not ok
		end)
		open[x][y] = nil
		return ok, why
	end
	local ok1, why1 = cmp(t1, t2, "")
	if not ok1 then return false, why1 end
	return cmp(t2, t1, "")
end

-- Whether x is an element of the list t.
function M.table_has(t, x)
	check(t, 1, "table_has", "table")
	for _, e in ipairs(t) do
		if e == x then return true end
	end
	return false
end

-- The list t without repeated elements (the first of each kept, in order).
function M.table_unique(t)
	check(t, 1, "table_unique", "table")
	local r = {}
	for _, v in ipairs(t) do
		if not M.table_has(r, v) then r[#r + 1] = v end
	end
	return r
end

-- f(v, k) for every entry of t, the non-nil results in a list (t nil: {}).
function M.map(f, t)
	check(f, 1, "map", "function")
	check(t, 2, "map", "table or nil")
	local r = {}
	if t == nil then return r end
	each(t, function(v, k)
		local x = f(v, k)
		if x ~= nil then r[#r + 1] = x end
	end)
	return r
end

-- f(v, i) over the list part of t, the non-nil results in a list.
function M.imap(f, t)
	check(f, 1, "imap", "function")
	check(t, 2, "imap", "table or nil")
	local r = {}
	if t == nil then return r end
	for i, v in ipairs(t) do
		local x = f(v, i)
		if x ~= nil then r[#r + 1] = x end
	end
	return r
end

-- The values v of t (every entry) for which f(v, k) is true, in a list.
function M.filter(f, t)
	check(f, 1, "filter", "function")
	check(t, 2, "filter", "table or nil")
	local r = {}
	if t == nil then return r end
	each(t, function(v, k)
		if f(v, k) then r[#r + 1] = v end
	end)
	return r
end

-- Calls f(v, k) for every entry of t (nothing for t nil).
function M.foreach(f, t)
	check(f, 1, "foreach", "function")
	check(t, 2, "foreach", "table or nil")
	if t == nil then return end
	each(t, function(v, k) f(v, k) end)
end

-- val = f(val, v, k) over every entry of t; the last val (uutils' foldr:
-- the accumulator comes first).
function M.foldr(f, val, t)
	check(f, 1, "foldr", "function")
	check(t, 3, "foldr", "table or nil")
	if t == nil then return val end
	each(t, function(v, k) val = f(val, v, k) end)
	return val
end

-- fun(v, parent, k) for every entry of the tree root, pre-order, where
-- pred(v, parent, k) holds (or pred is nil); the results in a list.
-- Tables are descended into whether or not pred held for them, except a
-- table met again inside itself (uutils: endless recursion).
function M.maptree(fun, root, pred)
	check(fun, 1, "maptree", "function")
	check(root, 2, "maptree", "table")
	check(pred, 3, "maptree", "function or nil")
	local r, path = {}, {}
	local function walk(tab)
		path[tab] = true
		each(tab, function(v, k)
			if not pred or pred(v, tab, k) then r[#r + 1] = fun(v, tab, k) end
			if type(v) == "table" and not path[v] then walk(v) end
		end)
		path[tab] = nil
	end
	walk(root)
	return r
end

-- The elements of the nested lists t in one flat list ({t} for a value).
function M.flatten(t)
	local r, path, cyclic = {}, {}, false
	local function add(x)
		if type(x) ~= "table" then
			r[#r + 1] = x
		elseif path[x] then
			cyclic = true
		else
			path[x] = true
			for _, v in ipairs(x) do add(v) end
			path[x] = nil
		end
	end
	add(t)
	if cyclic then error("bad argument #1 to 'utils.flatten' (a list that contains itself)", 2) end
	return r
end

-- The pieces of str between matches of the Lua pattern pat: an empty piece
-- before a leading match and after a trailing one is dropped, empty pieces
-- between two matches are kept ("a,,b" -> a, "", b; ",a," -> a).
function M.split(str, pat)
	check(str, 1, "split", "string")
	check(pat, 2, "split", "string")
	local r, from = {}, 1
	while true do
		local s, e = str:find(pat, from)
		if not s then break end
		if e < s then error("split: the pattern '" .. pat .. "' matches the empty string", 2) end
		if s > 1 then r[#r + 1] = str:sub(from, s - 1) end
		from = e + 1
	end
	if from <= #str then r[#r + 1] = str:sub(from) end
	return r
end

-- The part of a dotted (or backslashed) name after its last separator.
function M.basename(n)
	check(n, 1, "basename", "string")
	if not n:find("[\\.]") then return n end
	local pieces = M.split(n, "[\\.]")
	return pieces[#pieces]
end

-- s without leading and trailing white space (trim), leading only (ltrim),
-- trailing only (rtrim). strip is trim.
function M.trim(s)
	check(s, 1, "trim", "string")
	return M.rtrim(M.ltrim(s))
end

function M.ltrim(s)
	check(s, 1, "ltrim", "string")
	return (s:gsub("^%s+", ""))
end

function M.rtrim(s)
	check(s, 1, "rtrim", "string")
	local n = #s
	while n > 0 and s:find("^%s", n) do n = n - 1 end
	return s:sub(1, n)
end

M.strip = M.trim

-- str padded on the left (lpad) or right (rpad) with char (default a
-- space) to len; strlen is the length counted for str (default #str).
function M.lpad(str, len, char, strlen)
	check(str, 1, "lpad", "string")
	check(len, 2, "lpad", "number")
	check(char, 3, "lpad", "string or nil")
	check(strlen, 4, "lpad", "number or nil")
	return string.rep(char or " ", len - (strlen or #str)) .. str
end

function M.rpad(str, len, char, strlen)
	check(str, 1, "rpad", "string")
	check(len, 2, "rpad", "number")
	check(char, 3, "rpad", "string or nil")
	check(strlen, 4, "rpad", "number or nil")
	return str .. string.rep(char or " ", len - (strlen or #str))
end

-- tpl with every $NAME of params replaced by tostring(value) (longer names
-- first, so $ab is not taken for $a followed by b), and the list of the
-- $NAMEs left unexpanded.
function M.expand(tpl, params)
	check(tpl, 1, "expand", "string")
	check(params, 2, "expand", "table")
	local names = {}
	for name in pairs(params) do names[#names + 1] = name end
	table.sort(names, function(a, b)
		if #a ~= #b then return #a > #b end
		return a < b
	end)
	for _, name in ipairs(names) do
		local text = tostring(params[name])
		tpl = tpl:gsub("%$" .. name, function() return text end)
	end
	local left = {}
	for name in tpl:gmatch("%$([%w_]+)") do left[#left + 1] = name end
	return tpl, left
end

-- A new list of the values of car and then of each further table given.
function M.append(car, ...)
	check(car, 1, "append", "table")
	local r = {}
	local function add(v) r[#r + 1] = v end
	each(car, add)
	for i = 1, select("#", ...) do
		each(check((select(i, ...)), i + 1, "append", "table"), add)
	end
	return r
end

-- The first element of t (car), a new list of the others (cdr), a new list
-- of x followed by the elements of t (cons).
function M.car(t)
	check(t, 1, "car", "table")
	return t[1]
end

function M.cdr(t)
	check(t, 1, "cdr", "table")
	local r = {}
	for i = 2, #t do r[i - 1] = t[i] end
	return r
end

function M.cons(x, t)
	check(t, 2, "cons", "table")
	local r = { x }
	for _, v in ipairs(t) do r[#r + 1] = v end
	return r
end

-- The larger (max) or smaller (min) of two numbers.
function M.max(x1, x2)
	check(x1, 1, "max", "number or string")
	check(x2, 2, "max", type(x1))
	if x1 > x2 then return x1 end
	return x2
end

function M.min(x1, x2)
	check(x1, 1, "min", "number or string")
	check(x2, 2, "min", type(x1))
	if x1 > x2 then return x2 end
	return x1
end

-- Each byte of str as two hex digits, each followed by spacer (default
-- none), all in lower case.
function M.str_to_hexstr(str, spacer)
	check(str, 1, "str_to_hexstr", "string")
	check(spacer, 2, "str_to_hexstr", "string or nil")
	spacer = spacer or ""
	return (str:gsub(".", function(c) return string.format("%02x", c:byte()) .. spacer end):lower())
end

return M
