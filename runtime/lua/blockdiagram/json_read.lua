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

-- Decodes the JSON text s. Returns the value, or nil and
-- "line L column C: problem".
function M.decode(s)
	local pos = 1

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

	function value()
		skip()
		local c = sub(s, pos, pos)
		if c == "{" or c == "[" then
			-- members or elements up to the closing bracket, comma-separated
			local close = c == "{" and "}" or "]"
			local t = {}
			pos = pos + 1
			skip()
			if sub(s, pos, pos) == close then pos = pos + 1; return t end
			while true do
				if close == "}" then
					skip()
					if sub(s, pos, pos) ~= '"' then fail("expected a string key") end
					local k = str()
					skip()
					if sub(s, pos, pos) ~= ":" then fail("expected ':'") end
					pos = pos + 1
					t[k] = value()
				else
					t[#t + 1] = value()
				end
				skip()
				c = sub(s, pos, pos)
				pos = pos + 1
				if c == close then return t end
				if c ~= "," then pos = pos - 1; fail("expected ',' or '" .. close .. "'") end
			end
		elseif c == '"' then
			return str()
		elseif find(s, "^true", pos) then pos = pos + 4; return true
		elseif find(s, "^false", pos) then pos = pos + 5; return false
		elseif find(s, "^null", pos) then pos = pos + 4; return null
		else
			local num = s:match("^-?%d+%.?%d*[eE][-+]?%d+", pos) or s:match("^-?%d+%.?%d*", pos)
			if not num or num:match("^-?0%d") or num:match("%.$") or num:match("%.[eE]") then
				fail("unexpected character")
			end
			pos = pos + #num
			return tonumber(num)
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
	error(res, 0)
end

-- Reads and decodes a JSON file. Returns the value, or nil and an error
-- message "FILE: ...".
function M.read_file(path)
	local f, err = io.open(path, "rb")
	if not f then return nil, err end
	local text = f:read("*a")
	f:close()
	local v, perr = M.decode(text)
	if perr then return nil, path .. ": invalid JSON: " .. perr end
	return v
end

return M
