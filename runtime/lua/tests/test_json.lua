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

t.finish()
