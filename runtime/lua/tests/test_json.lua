-- Unit tests of the canonical JSON writer and the JSON reader. The number
-- fixture (node: x.toPrecision(17) and String(x)) holds edge cases, random
-- values, every power of two and random bit patterns.
local t = dofile((arg[0]:match("^(.*)/[^/]*$") or ".") .. "/harness.lua")
local w = require("blockdiagram.json_write")
local r = require("blockdiagram.json_read")

t.case("numbers as JavaScript String(n) (fixture made with node)", function()
	local n = 0
	for line in io.lines(t.fixtures .. "/numbers.txt") do
		local x, js = line:match("^(%S+) (%S+)$")
		t.eq(w.number(tonumber(x)), js, x)
		n = n + 1
	end
	t.truthy(n > 5000, "fixture read")
end)

t.case("negative zero, NaN and infinities", function()
	t.eq(w.number(-0.0), "0")
	t.eq(select(1, pcall(w.number, 0 / 0)), false)
	t.eq(select(1, pcall(w.number, math.huge)), false)
	t.eq(select(2, pcall(w.encode, { a = { 1, -math.huge } })), "$.a[2]: invalid number (NaN or infinity)")
end)

t.case("strings escaped as JSON.stringify", function()
	t.eq(w.string('a"b\\c'), '"a\\"b\\\\c"')
	t.eq(w.string("\b\f\n\r\t"), '"\\b\\f\\n\\r\\t"')
	t.eq(w.string("\0\1\31\127"), '"\\u0000\\u0001\\u001f\127"')
	t.eq(w.string("é€😀/"), '"é€😀/"')
	t.eq(select(1, pcall(w.string, "\255")), false)
	t.eq(select(1, pcall(w.string, "\237\160\128")), false) -- a surrogate
	t.eq(select(1, pcall(w.string, "\192\128")), false)     -- overlong
end)

t.case("tables: lists, objects, empty, mixed", function()
	t.eq(w.encode({}), "{}")
	t.eq(w.encode({ 1, "a", true, false, w.null }), '[1,"a",true,false,null]')
	t.eq(w.encode({ b = 1, a = { c = {} }, ["A"] = 2 }), '{"A":2,"a":{"c":{}},"b":1}')
	t.eq(select(2, pcall(w.encode, { 1, 2, x = 3 })), "$: invalid value: a table must be a list (keys 1..n) or have only string keys")
	t.eq(select(2, pcall(w.encode, { [2] = 1 })), "$: invalid value: a table must be a list (keys 1..n) or have only string keys")
	t.eq(select(2, pcall(w.encode, { f = print })), "$.f: invalid value of type function")
	t.eq(w.table_kind({ [1] = 1, [2] = 2 }), "array")
	t.eq(w.table_kind({ [1.5] = 1 }), nil)
end)

t.case("reader: values, escapes, surrogate pairs, null", function()
	local v = r.decode(' { "a" : [1, -2.5e2, 0, true, false, null], "s": "\\u00e9\\ud83d\\ude00\\n\\/", "o": {} } ')
	t.eq(v.a[2], -250)
	t.eq(v.a[6], w.null)
	t.eq(v.s, "é😀\n/")
	t.eq(next(v.o), nil)
	t.eq(w.encode(v), '{"a":[1,-250,0,true,false,null],"o":{},"s":"é😀\\n/"}')
end)

t.case("reader: duplicate keys, the last wins", function()
	t.eq(r.decode('{"a":1,"a":2}').a, 2)
end)

t.case("reader: errors with line and column", function()
	local cases = {
		{ "[1,]", "line 1 column 4: unexpected character" },
		{ "01", "line 1 column 1: unexpected character" },
		{ "{\n\"a\" 1}", "line 2 column 5: expected ':'" },
		{ '"abc', "line 1 column 1: unterminated string" },
		{ "[1] x", "line 1 column 5: trailing characters" },
		{ '"a\1"', "line 1 column 3: control character in string" },
		{ "1.", "line 1 column 1: unexpected character" },
	}
	for _, c in ipairs(cases) do
		local v, err = r.decode(c[1])
		t.eq(v, nil, c[1])
		t.eq(err, c[2], c[1])
	end
end)

t.case("round trip of the catalog fixture", function()
	local cat = assert(r.read_file(t.fixtures .. "/catalog.json"))
	local once = w.encode(cat)
	t.eq(w.encode(assert(r.decode(once))), once)
end)

t.case("reader: long numbers in linear time, out-of-range numbers refused", function()
	-- 400,000 digits: a backtracking pattern took minutes on this
	local digits = string.rep("7", 400000)
	t.eq(r.decode("[0." .. digits .. "]")[1], tonumber("0." .. digits))
	t.eq(r.decode("-" .. string.rep("1", 300) .. "e-300") < 0, true)
	for _, s in ipairs({ digits, "1e400", "-1e400", "1.5e" .. digits }) do
		t.eq(select(2, r.decode(s)), "line 1 column 1: number out of range", s:sub(1, 12))
	end
	for _, s in ipairs({ "1e", "1E+", "-", "-01", "1.e5", ".5" }) do
		t.eq(select(2, r.decode(s)), "line 1 column 1: unexpected character", s)
	end
end)

t.case("reader: nesting deeper than MAX_DEPTH refused with its JSON path", function()
	t.eq(r.MAX_DEPTH, 200)
	local ok = string.rep("[", 200) .. string.rep("]", 200)
	t.truthy(r.decode(ok), "200 levels")
	local v, err, where = r.decode(string.rep("[", 100000))
	t.eq(v, nil)
	t.eq(err, "nested deeper than 200 levels")
	t.eq(where, "$" .. string.rep("[0]", 200))
	v, err, where = r.decode('{"a": [1, {"b": ' .. string.rep("{\"c\":", 300))
	t.eq(where, "$.a[1].b" .. string.rep(".c", 197))
	local path = os.tmpname()
	local f = assert(io.open(path, "wb"))
	f:write(string.rep("[", 1000))
	f:close()
	t.eq(select(2, r.read_file(path)), path .. ": $" .. string.rep("[0]", 200) .. ": nested deeper than 200 levels")
	os.remove(path)
end)

t.case("read_file: only regular files, at most MAX_BYTES", function()
	local file = require("blockdiagram.file")
	t.eq(select(2, r.read_file("/nonexistent/x.json")), "/nonexistent/x.json: cannot open the file")
	local path = os.tmpname()
	local f = assert(io.open(path, "wb"))
	f:write("[", string.rep(" ", file.MAX_BYTES), "]")
	f:close()
	t.eq(select(2, r.read_file(path)),
		path .. ": larger than 16777216 bytes (the limit for usc and JSON files)")
	os.remove(path)
	if not pcall(require, "ffi") then return end -- plain Lua 5.1 cannot tell a FIFO before opening it
	t.eq(select(2, r.read_file("/dev/zero")), "/dev/zero: not a regular file")
	os.remove(path)
	assert(os.execute("mkfifo '" .. path .. "'") == 0)
	t.eq(select(2, r.read_file(path)), path .. ": not a regular file")
	os.remove(path)
end)

t.finish()
