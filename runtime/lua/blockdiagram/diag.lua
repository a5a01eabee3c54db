-- Diagnostics and source positions: the FILE:LINE rule of
-- docs/composition-rules.md section 0, computed lazily (text search is
-- only paid for when a diagnostic is reported).
local M = {}

local sources = {} -- file path -> contents (false: unreadable)

-- The contents of file (cached), or false when it cannot be read.
local function source(file)
	local s = sources[file]
	if s == nil then
		local f = io.open(file, "rb")
		s = f and f:read("*a") or false
		if f then f:close() end
		sources[file] = s
	end
	return s
end

-- Forgets cached file contents (files may change between two flattens)
-- and the positions made so far.
function M.reset()
	sources, newlines, lines, searches, quoted = {}, {}, {}, {}, {}
	interned = {}
end

local newlines = {} -- file path -> byte offsets of its newlines, in order
local lines = {}    -- file path -> anchor -> its line (the line rule's answer)

-- The 1-based line of byte offset in the contents s of file: one more than
-- the newlines before it (found by halving the file's list of them, made
-- once: many diagnostics in one large file stay linear).
local function line_at(file, s, offset)
	local nl = newlines[file]
	if not nl then
		nl = {}
		local i = s:find("\n", 1, true)
		while i do
			nl[#nl + 1] = i
			i = s:find("\n", i + 1, true)
		end
		newlines[file] = nl
	end
	local lo, hi = 1, #nl -- the answer: 1 + the number of newlines before offset
	while lo <= hi do
		local mid = math.floor((lo + hi) / 2)
		if nl[mid] < offset then lo = mid + 1 else hi = mid - 1 end
	end
	return lo
end

local NO_ANCHOR = {}

local searches = {} -- file path -> how many anchors were searched in it
local quoted = {}   -- file path -> quote -> text -> offset of its first q..text..q

-- Where every text between two consecutive quote characters q of s first
-- appears (offset of the opening quote). q .. a .. q first appears in s
-- where a first appears here, for every a without q in it: its opening q
-- is one of the quotes and the next quote closes it.
local function quoted_index(s, q)
	local idx = {}
	local i = s:find(q, 1, true)
	while i do
		local j = s:find(q, i + 1, true)
		if not j then break end
		local text = s:sub(i + 1, j - 1)
		if idx[text] == nil then idx[text] = i end
		i = j
	end
	return idx
end

-- The offset of the first q .. anchor .. q in the contents s of file, or
-- nil. A file asked about many times (many diagnostics) is indexed once
-- instead of searched each time.
local function find_quoted(file, s, anchor, q)
	anchor = tostring(anchor)
	if (searches[file] or 0) < 16 or anchor:find(q, 1, true) then
		return s:find(q .. anchor .. q, 1, true)
	end
	local by_q = quoted[file]
	if not by_q then by_q = {}; quoted[file] = by_q end
	local idx = by_q[q]
	if not idx then idx = quoted_index(s, q); by_q[q] = idx end
	return idx[anchor]
end

-- The line rule: first line holding "anchor", else 'anchor', else the
-- first line holding bd.system, else 1. Remembered per file and anchor.
function M.line_of(file, anchor)
	local s = source(file)
	if not s then return 1 end
	local in_file = lines[file]
	if not in_file then in_file = {}; lines[file] = in_file end
	local key = anchor == nil and NO_ANCHOR or anchor
	local line = in_file[key]
	if line then return line end
	local i
	if anchor then
		searches[file] = (searches[file] or 0) + 1
		i = find_quoted(file, s, anchor, '"') or find_quoted(file, s, anchor, "'")
	end
	i = i or s:find("bd.system", 1, true)
	line = i and line_at(file, s, i) or 1
	in_file[key] = line
	return line
end

-- Positions in Lua files: file -> anchor -> position. A position is never
-- changed once made, and a file mounted many times declares the same
-- elements again and again: one table per place, not one per mount.
local interned = {}

-- A position: { file, anchor } for Lua files, { file, jpath } for JSON.
function M.pos(file, anchor, jpath)
	if jpath ~= nil or file == nil or (anchor ~= nil and type(anchor) ~= "string") then
		return { file = file, anchor = anchor, jpath = jpath }
	end
	local in_file = interned[file]
	if not in_file then in_file = {}; interned[file] = in_file end
	local key = anchor == nil and NO_ANCHOR or anchor
	local p = in_file[key]
	if not p then p = { file = file, anchor = anchor }; in_file[key] = p end
	return p
end

-- "FILE:LINE" or "FILE: JPATH" (or nil) for a position.
function M.where(pos)
	if not pos or not pos.file then return nil end
	if pos.jpath then return pos.file .. ": " .. pos.jpath end
	return pos.file .. ":" .. M.line_of(pos.file, pos.anchor)
end

-- A diagnostic table for msg at pos (pos may be nil: no location).
function M.make(level, pos, msg)
	local d = { level = level, msg = msg }
	local where = M.where(pos)
	if pos and pos.file then
		d.file = pos.file
		if pos.jpath then d.jpath = pos.jpath else d.line = M.line_of(pos.file, pos.anchor) end
	end
	local lead = level == "warning" and "warning: " or ""
	d.text = where and (where .. ": " .. lead .. msg) or (lead .. msg)
	return d
end

-- Raises an error diagnostic (caught by bd.flatten).
function M.raise(pos, msg)
	error(M.make("error", pos, msg), 0)
end

-- A diagnostic for any value caught by pcall: our own tables pass, Lua
-- error strings (already "FILE:LINE: msg") become an error diagnostic.
function M.from_error(e)
	if type(e) == "table" and e.level then return e end
	local text = tostring(e)
	local file, line, msg = text:match("^(.-):(%d+): (.*)$")
	return { level = "error", file = file, line = tonumber(line), msg = msg or text, text = text }
end

-- True when the list of diagnostics holds an error.
function M.has_errors(diags)
	for _, d in ipairs(diags) do
		if d.level == "error" then return true end
	end
	return false
end

-- Turns warnings into errors (opts.werror).
function M.promote(diags)
	for i, d in ipairs(diags) do
		if d.level == "warning" then
			d = { level = "error", file = d.file, line = d.line, jpath = d.jpath, msg = d.msg,
				text = d.text:gsub(": warning: ", ": ", 1):gsub("^warning: ", "", 1) }
			diags[i] = d
		end
	end
	return diags
end

return M
