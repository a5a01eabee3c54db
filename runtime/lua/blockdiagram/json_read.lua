-- JSON reader (RFC 8259) for .json models, catalogs and plugin answers.
-- Arrays become tables with keys 1..n, objects tables with string keys,
-- null the json_write.null sentinel; duplicate keys: the last wins.
local null = require("blockdiagram.json_write").null

local M = {}

local byte, sub, char, find = string.byte, string.sub, string.char, string.find

-- The UTF-8 encoding of code point cp (a lone surrogate is encoded as is).
local function utf8_char(cp)
	if cp < 0x80 then return char(cp) end
	if cp < 0x800 then
		return char(0xC0 + math.floor(cp / 64), 0x80 + cp % 64)
	end
	if cp < 0x10000 then
		return char(0xE0 + math.floor(cp / 4096), 0x80 + math.floor(cp / 64) % 64, 0x80 + cp % 64)
	end
	return char(0xF0 + math.floor(cp / 262144), 0x80 + math.floor(cp / 4096) % 64,
		0x80 + math.floor(cp / 64) % 64, 0x80 + cp % 64)
end

local SIMPLE_ESCAPES = { ['"'] = '"', ["\\"] = "\\", ["/"] = "/", b = "\b",
	f = "\f", n = "\n", r = "\r", t = "\t" }

-- The deepest nesting of arrays and objects decode accepts (docs/launcher.md,
-- "Limits"): deeper input is refused with the JSON path of the array or
-- object that goes past it, never a stack overflow.
M.MAX_DEPTH = 200

-- The JSON path of keys[1..n] (object keys as ".k", 0-based array indexes
-- as "[i]"), the notation of diagnostics (composition-rules section 0).
local function jpath(keys, n)
	local parts = { "$" }
	for i = 1, n do
		local k = keys[i]
		parts[i + 1] = type(k) == "number" and ("[" .. k .. "]") or ("." .. k)
	end
	return table.concat(parts)
end

-- Decodes the JSON text s. Returns the value, or nil and
-- "line L column C: problem", or, for nesting deeper than M.MAX_DEPTH, nil,
-- "nested deeper than N levels" and the JSON path where it happens.
-- Time and memory are linear in #s (numbers are scanned, not matched with
-- a backtracking pattern).
function M.decode(s)
	local pos = 1
	local depth = 0
	local keys = {} -- keys[d]: the key or 0-based index of the value open at depth d

	local function fail(msg)
		local line, col = 1, 1
		for i = 1, math.min(pos, #s + 1) - 1 do
			if byte(s, i) == 10 then line, col = line + 1, 1 else col = col + 1 end
		end
		error({ json_error = "line " .. line .. " column " .. col .. ": " .. msg }, 0)
	end

	local function skip()
		pos = find(s, "[^ \t\r\n]", pos) or #s + 1
	end

	local value

	local function str()
		local start = pos
		pos = pos + 1
		-- no escape (nearly every string): the text as it is
		local q = find(s, '["\\%c]', pos)
		if q and byte(s, q) == 34 then
			local text = sub(s, pos, q - 1)
			pos = q + 1
			return text
		end
		local parts = {}
		while true do
			local i = find(s, '["\\%c]', pos)
			if not i then pos = start; fail("unterminated string") end
			parts[#parts + 1] = sub(s, pos, i - 1)
			local c = sub(s, i, i)
			pos = i + 1
			if c == '"' then break end
			if c ~= "\\" then pos = i; fail("control character in string") end
			local e = sub(s, pos, pos)
			local simple = SIMPLE_ESCAPES[e]
			if simple then
				parts[#parts + 1] = simple
				pos = pos + 1
			elseif e == "u" then
				local hex = sub(s, pos + 1, pos + 4)
				if not hex:match("^%x%x%x%x$") then fail("bad \\u escape") end
				local cp = tonumber(hex, 16)
				pos = pos + 5
				if cp >= 0xD800 and cp <= 0xDBFF and sub(s, pos, pos + 1) == "\\u" then
					local lo = tonumber(sub(s, pos + 2, pos + 5), 16)
					if lo and lo >= 0xDC00 and lo <= 0xDFFF then
						cp = 0x10000 + (cp - 0xD800) * 1024 + (lo - 0xDC00)
						pos = pos + 6
					end
				end
				parts[#parts + 1] = utf8_char(cp)
			else
				fail("bad escape")
			end
		end
		return table.concat(parts)
	end

	-- A number at pos: -?int(.digits)?([eE][-+]?digits)?, each part found by
	-- an anchored run of one class (linear; "%d+%.?%d*[eE]" backtracks and
	-- took quadratic time on long digit strings). A leading zero followed by
	-- digits, a "." without digits: "unexpected character" at the number.
	local function number()
		local _, e = find(s, "^-?%d+", pos)
		if not e then fail("unexpected character") end
		local first = byte(s, pos) == 45 and pos + 1 or pos
		if byte(s, first) == 48 and e > first then fail("unexpected character") end
		if byte(s, e + 1) == 46 then -- "."
			local _, f = find(s, "^%d+", e + 2)
			if not f then fail("unexpected character") end
			e = f
		end
		local c = byte(s, e + 1)
		if c == 101 or c == 69 then -- "e" "E"
			local _, x = find(s, "^[-+]?%d+", e + 2)
			if not x then fail("unexpected character") end
			e = x
		end
		local x = tonumber(sub(s, pos, e))
		-- beyond a double (1e400): refused, as the writer has no form for it
		if not x or x == math.huge or x == -math.huge then fail("number out of range") end
		pos = e + 1
		return x
	end

	-- An array or object at pos (c: its opening bracket), at depth+1.
	local function container(c)
		depth = depth + 1
		if depth > M.MAX_DEPTH then
			error({ json_depth = jpath(keys, depth - 1) }, 0)
		end
		local d = depth
		local close = c == "{" and "}" or "]"
		local t, n = {}, 0
		pos = pos + 1
		skip()
		if sub(s, pos, pos) == close then pos = pos + 1; depth = d - 1; return t end
		while true do
			if close == "}" then
				skip()
				if sub(s, pos, pos) ~= '"' then fail("expected a string key") end
				local k = str()
				skip()
				if sub(s, pos, pos) ~= ":" then fail("expected ':'") end
				pos = pos + 1
				keys[d] = k
				t[k] = value()
			else
				keys[d] = n
				n = n + 1
				t[n] = value()
			end
			skip()
			c = sub(s, pos, pos)
			pos = pos + 1
			if c == close then depth = d - 1; return t end
			if c ~= "," then pos = pos - 1; fail("expected ',' or '" .. close .. "'") end
		end
	end

	function value()
		skip()
		local c = sub(s, pos, pos)
		if c == "{" or c == "[" then
			return container(c)
		elseif c == '"' then
			return str()
		elseif find(s, "^true", pos) then pos = pos + 4; return true
		elseif find(s, "^false", pos) then pos = pos + 5; return false
		elseif find(s, "^null", pos) then pos = pos + 4; return null
		else
			return number()
		end
	end

	local ok, res = pcall(function()
		local v = value()
		skip()
		if pos <= #s then fail("trailing characters") end
		return v
	end)
	if ok then return res end
	if type(res) == "table" and res.json_error then return nil, res.json_error end
	if type(res) == "table" and res.json_depth then
		return nil, "nested deeper than " .. M.MAX_DEPTH .. " levels", res.json_depth
	end
	error(res, 0)
end

-- Reads and decodes a JSON file (a regular file within the size limit of
-- blockdiagram.file). Returns the value, or nil and an error message
-- "FILE: ...": "FILE: invalid JSON: line L column C: ...", or for too deep
-- nesting "FILE: JPATH: nested deeper than 200 levels".
function M.read_file(path)
	local text, err = require("blockdiagram.file").read(path)
	if not text then return nil, err end
	local v, perr, where = M.decode(text)
	if where then return nil, path .. ": " .. where .. ": " .. perr end
	if perr then return nil, path .. ": invalid JSON: " .. perr end
	return v
end

return M
