-- Diagnostics and source positions: the FILE:LINE rule of
-- docs/composition-rules.md section 0, computed lazily (text search is
-- only paid for when a diagnostic is reported).
local null = require("blockdiagram.json_write").null

local M = {}

local sources = {} -- file path -> contents (false: unreadable)

-- The contents of file (cached), or false when it cannot be read.
local function source(file)
	local s = sources[file]
	if s == nil then
		s = require("blockdiagram.file").read(file) or false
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

-- The offset of the first `word` written as a table key in s from init
-- on (not preceded by a letter, digit or _, then spaces and one "="), or
-- nil. stop: give up at that offset (nil: the end).
local function find_table_key(s, word, init, stop)
	local pat = "%f[%w_]" .. word:gsub("%p", "%%%0") .. "%s*="
	local i, j = s:find(pat, init)
	while i and s:sub(j + 1, j + 1) == "=" do i, j = s:find(pat, j + 1) end
	if i and stop and i >= stop then return nil end
	return i
end

-- The offset of the first "anchor" (else 'anchor') in s from init on.
local function find_anchor_from(s, anchor, init)
	return s:find('"' .. anchor .. '"', init, true) or s:find("'" .. anchor .. "'", init, true)
end

-- The line rule (docs/composition-rules.md section 0): the first line
-- holding "anchor", else 'anchor', searched from the first `section =`
-- table key on when there is a section, skipping the nth first there (an
-- element with the anchor of n earlier ones of its list); when there is
-- no section or the anchor does not follow, the first in the whole file (a
-- block named like a module is found in `blocks`, not in `imports`); else
-- the first line holding bd.system, else 1. With a config key: the first
-- line from the anchor on, before the next `name =`, that writes `key =`,
-- else the anchor's line. Remembered per file and (section, nth, anchor,
-- key).
function M.line_of(file, anchor, section, key, nth)
	local s = source(file)
	if not s then return 1 end
	local in_file = lines[file]
	if not in_file then in_file = {}; lines[file] = in_file end
	local id = anchor == nil and NO_ANCHOR or anchor
	if (section or key) and anchor then
		id = (section or "") .. "\0" .. (nth or 0) .. "\0" .. anchor .. "\0" .. (key or "")
	end
	local line = in_file[id]
	if line then return line end
	local i
	if anchor then
		anchor = tostring(anchor)
		local from = section and find_table_key(s, section, 1)
		if from then
			i = find_anchor_from(s, anchor, from)
			for _ = 1, nth or 0 do i = i and find_anchor_from(s, anchor, i + 1) end
		end
		if not i then
			searches[file] = (searches[file] or 0) + 1
			i = find_quoted(file, s, anchor, '"') or find_quoted(file, s, anchor, "'")
		end
		if i and key then
			i = find_table_key(s, key, i + 1, find_table_key(s, "name", i + 1)) or i
		end
	end
	i = i or s:find("bd.system", 1, true)
	line = i and line_at(file, s, i) or 1
	in_file[id] = line
	return line
end

-- Positions in Lua files: file -> anchor -> position. A position is never
-- changed once made, and a file mounted many times declares the same
-- elements again and again: one table per place, not one per mount.
local interned = {}

-- A position: { file, anchor, section } for Lua files (section: the
-- system key whose list declares the element, for the line rule), { file,
-- jpath } for JSON.
function M.pos(file, anchor, jpath, section, nth)
	if jpath ~= nil or file == nil or (anchor ~= nil and type(anchor) ~= "string") then
		return { file = file, anchor = anchor, jpath = jpath }
	end
	local in_file = interned[file]
	if not in_file then in_file = {}; interned[file] = in_file end
	local id = anchor == nil and NO_ANCHOR or anchor
	if section and anchor then id = section .. "\0" .. (nth or 0) .. "\0" .. anchor end
	local p = in_file[id]
	if not p then
		p = { file = file, anchor = anchor, section = section, nth = section and nth ~= 0 and nth or nil }
		in_file[id] = p
	end
	return p
end

-- The position of the value of config `key` of the configuration entry at
-- pos: its own line in a Lua file (the line rule's key search); a JSON
-- entry's position as it is.
function M.key_pos(pos, key)
	if not pos or pos.jpath or not pos.file or pos.anchor == nil then return pos end
	local keyed = pos.keyed
	if not keyed then keyed = {}; pos.keyed = keyed end
	local p = keyed[key]
	if not p then
		p = { file = pos.file, anchor = pos.anchor, section = pos.section, nth = pos.nth, key = key }
		keyed[key] = p
	end
	return p
end

-- The line of a position in a Lua file.
local function pos_line(pos)
	return M.line_of(pos.file, pos.anchor, pos.section, pos.key, pos.nth)
end

-- "FILE:LINE" or "FILE: JPATH" (or nil) for a position.
function M.where(pos)
	if not pos or not pos.file then return nil end
	if pos.jpath then return pos.file .. ": " .. pos.jpath end
	return pos.file .. ":" .. pos_line(pos)
end

-- A diagnostic table for msg at pos (pos may be nil: no location).
-- subject (optional) names what the diagnostic is about, as data the
-- editor's commands and tests decide on instead of the message text
-- (docs/composition-rules.md section 0): { block = FQN, key = CONFIG KEY,
-- connection = { src = END, tgt = END } (json null: an absent end),
-- node_config = NAME }; code (optional) is the stable code of
-- shared-schema's DIAGNOSTIC_CODES.
function M.make(level, pos, msg, subject, code)
	local d = { level = level, msg = msg, subject = subject, code = code }
	local where = M.where(pos)
	if pos and pos.file then
		d.file = pos.file
		if pos.jpath then d.jpath = pos.jpath else d.line = pos_line(pos) end
	end
	local lead = level == "warning" and "warning: " or ""
	d.text = where and (where .. ": " .. lead .. msg) or (lead .. msg)
	return d
end

-- Raises an error diagnostic (caught by bd.flatten).
function M.raise(pos, msg, subject, code)
	error(M.make("error", pos, msg, subject, code), 0)
end

-- A subject about a connection by its ends (nil: an absent end).
function M.connection(src, tgt)
	if src == nil then src = null end
	if tgt == nil then tgt = null end
	return { connection = { src = src, tgt = tgt } }
end

-- A diagnostic for any value caught by pcall: our own tables pass, Lua
-- error strings (already "FILE:LINE: msg") become an error diagnostic.
function M.from_error(e)
	if type(e) == "table" and e.level then return e end
	if M.odd_error(e) then return M.make("error", nil, M.odd_error(e)) end
	local text = e
	local file, line, msg = text:match("^(.-):(%d+): (.*)$")
	return { level = "error", file = file, line = tonumber(line), msg = msg or text, text = text }
end

-- s with every control byte (newline and tab too) written as \DDD, also
-- the C1 controls (UTF-8 \194\128..\194\159): a message quoting a
-- file's bytes cannot move the cursor or recolour a terminal, and is one
-- line (docs/launcher.md, "Limits"; the TypeScript reader does the same).
-- keep_newlines: newlines stay (a message of several lines of our own).
function M.printable(s, keep_newlines)
	s = tostring(s)
	if not s:find("[%z\1-\31\127\194]") then return s end
	local controls = keep_newlines and "[%z\1-\9\11-\31\127]" or "[%z\1-\31\127]"
	s = s:gsub(controls, function(c) return ("\\%03d"):format(c:byte()) end)
	return (s:gsub("\194([\128-\159])", function(c) return ("\\194\\%03d"):format(c:byte()) end))
end

-- The message of an error value that is not a message: LuaJIT's "not
-- enough memory" and error() called with a table, nil or a number
-- (tostring gave "table: 0x55..."). nil for an ordinary message or a
-- diagnostic.
function M.odd_error(e)
	if e == "not enough memory" then return "out of memory (ubx-launch gives the Lua code at most -luamem MB, 1024 by default)" end
	if type(e) == "table" and e.level then return nil end -- a diagnostic
	if type(e) ~= "string" then return "error object is a " .. type(e) .. " value" end
	return nil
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
				subject = d.subject, code = d.code,
				text = d.text:gsub(": warning: ", ": ", 1):gsub("^warning: ", "", 1) }
			diags[i] = d
		end
	end
	return diags
end

return M
