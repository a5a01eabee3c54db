-- Loading usc files: path resolution (relative to the calling file, then
-- UBX_USC_PATH), include-cycle detection, the restricted environment of
-- Lua usc files and the reading of .json models (rules section 1).
local diag = require("blockdiagram.diag")
local file = require("blockdiagram.file")
local json_read = require("blockdiagram.json_read")
local json_write = require("blockdiagram.json_write")
local system = require("blockdiagram.system")
local utils_io = require("utils_io")

local M = {}

local stack = {}      -- normalized paths of the files being loaded
M.usc_path = {}       -- extra directories (opts.usc_path), before UBX_USC_PATH
M.module = nil        -- the blockdiagram module, set by blockdiagram.lua
-- Called with each file as its loading begins, and with the file loaded
-- before it (nil after the outermost) as it ends: ubx-launch names the
-- file in "interrupted while loading FILE". nil: nobody asks.
M.on_file = nil

-- The file being executed (innermost), or nil outside any load.
function M.current_file()
	return stack[#stack]
end

-- Normalizes a "/"-separated path: drops empty and "." segments, resolves
-- ".." against the previous segment when there is one.
function M.normalize(p)
	local abs = p:sub(1, 1) == "/"
	local out = {}
	for seg in p:gmatch("[^/]+") do
		if seg == ".." and #out > 0 and out[#out] ~= ".." then
			out[#out] = nil
		elseif seg == ".." and abs then -- "/.." is "/"
		elseif seg ~= "." and seg ~= "" then
			out[#out + 1] = seg
		end
	end
	return (abs and "/" or "") .. table.concat(out, "/")
end

-- The directory part of a path ("" when it has none).
function M.dir(f)
	return f:match("^(.*)/[^/]*$") or ""
end

-- p relative to directory d, normalized.
local function resolve(d, p)
	if d == "" then return M.normalize(p) end
	return M.normalize(d .. "/" .. p)
end

-- While bd.flatten loads its files, what is known about each: path ->
-- { kind, size (kind_of), text = contents, make = chunk maker (see chunk_of) }.
-- usc files cannot write files, so none changes while they are loaded; a
-- file mounted many times is looked up, read and compiled once. nil
-- outside a flatten (then every bd.load looks again).
local known = nil
local found = nil -- caller -> path -> the file bd.load(path) found from there

-- Starts (bd.flatten) and ends remembering files.
function M.begin()
	known, found = {}, {}
end

function M.finish()
	known, found = nil, nil
end

-- What is known about file f (nil outside a flatten).
local function known_file(f)
	if not known then return nil end
	local k = known[f]
	if not k then k = {}; known[f] = k end
	return k
end

-- What f is (blockdiagram.file.kind: "file" and its size, "directory",
-- "missing", or a kind that is never read, e.g. "FIFO"), looked up once
-- per flatten.
local function kind_of(f)
	local k = known_file(f)
	if k and k.kind ~= nil then return k.kind, k.size end
	local kind, size = file.kind(f)
	if k then k.kind, k.size = kind, size end
	return kind, size
end

-- nil when f is a regular file that can be read (within the size limit),
-- else the problem: nil, "missing" for nothing (or a directory) there, or
-- "PATH: not a regular file (FIFO)" / "PATH: file too large (...)".
local function unreadable(f)
	local kind, size = kind_of(f)
	if kind == "missing" or kind == "directory" then return "missing" end
	local problem = file.problem(kind, size)
	return problem and (f .. ": " .. problem)
end

-- The candidates for bd.load(path) called from the file `caller`.
function M.candidates(path, caller)
	if path:sub(1, 1) == "/" then return { M.normalize(path) } end
	local c = { resolve(caller and M.dir(caller) or "", path) }
	local dirs = {}
	for _, d in ipairs(M.usc_path) do dirs[#dirs + 1] = d end
	for d in (os.getenv("UBX_USC_PATH") or ""):gmatch("[^:]+") do dirs[#dirs + 1] = d end
	for _, d in ipairs(dirs) do c[#c + 1] = resolve(d, path) end
	return c
end

-- The first readable candidate, or nil and the "cannot find" message; a
-- candidate that exists but is not read (a FIFO, a device, too large)
-- is the error itself rather than skipped.
local function find(path, caller)
	local by_caller = found and found[caller or ""]
	if by_caller and by_caller[path] then return by_caller[path] end
	local c = M.candidates(path, caller)
	for _, f in ipairs(c) do
		local problem = unreadable(f)
		if not problem then
			if found then
				if not by_caller then by_caller = {}; found[caller or ""] = by_caller end
				by_caller[path] = f
			end
			return f
		end
		if problem ~= "missing" then return nil, problem end
	end
	return nil, "cannot find usc file '" .. path .. "' (tried: " .. table.concat(c, ", ") .. ")"
end

-- The "include cycle" message when f is being loaded already, else nil.
local function cycle(f)
	for i, g in ipairs(stack) do
		if g == f then
			local chain = {}
			for j = 1, #stack do chain[j] = stack[j] end
			chain[#chain + 1] = f
			return "include cycle: " .. table.concat(chain, " -> ")
		end
	end
	return nil
end

-- The names a usc file sees, and the libraries it gets a copy of.
local GLOBALS = { "assert", "error", "ipairs", "next", "pairs", "pcall", "select",
	"tonumber", "tostring", "type", "unpack", "xpcall", "setmetatable", "getmetatable",
	"rawequal", "rawget", "rawset" }

-- table.new(narray, nhash) of LuaJIT (a table made at its final size, not
-- grown by rehashing), or a plain table under Lua 5.1.
local ok_new, new_table = pcall(require, "table.new")
if not ok_new then new_table = function() return {} end end

local function usc_print(...)
	local parts = {}
	for i = 1, select("#", ...) do parts[i] = diag.printable(tostring((select(i, ...)))) end
	io.stderr:write(table.concat(parts, "\t"), "\n")
end

-- getmetatable as usc files see it: a string's metatable is the one of
-- every string in the process (its __index is the string library the
-- flattener itself calls), so it is not handed out; other values as usual.
local raw_getmetatable = getmetatable
local function usc_getmetatable(v)
	if type(v) == "string" then return nil end
	return raw_getmetatable(v)
end

-- A read-only view of the module table t (named `what` in the error): a
-- usc file sees the blockdiagram and utils modules the launcher itself
-- calls, and one that assigned bd.check = nil broke the launch with an
-- internal error (and every later file would see it). One view per table.
local views = setmetatable({}, { __mode = "k" })
local function read_only(t, what)
	local v = views[t]
	if not v then
		v = setmetatable({}, {
			__index = t,
			__newindex = function(_, k)
				error("the " .. what .. " module is read-only (field '" .. tostring(k) .. "')", 2)
			end,
			__metatable = false,
		})
		views[t] = v
	end
	return v
end

local function usc_require(name)
	if name == "blockdiagram" then return read_only(M.module, "blockdiagram") end
	if name == "utils" then return read_only(utils_io, "utils") end
	error("module '" .. tostring(name) .. "' is not available in usc files (only 'blockdiagram' and 'utils')", 2)
end

-- A copy of the library `name` (made at its final size).
local function copy_lib(name)
	local lib = _G[name]
	local n = 0
	for _ in pairs(lib) do n = n + 1 end
	local copy = new_table(0, n)
	for k, v in pairs(lib) do copy[k] = v end
	return copy
end

-- Every usc file gets its own copies of the libraries, so what one file
-- changes no other file sees, and the GLOBALS as they are in _G. Both
-- are looked up when the file first names them (most files name few or
-- none): a library is copied when the file first reads `string`, `table`
-- or `math`, and a global is read from _G, unless the file assigned that
-- name before; then they are kept in the environment. The environment table itself cannot be reached from a usc
-- file (no _G, getfenv or debug), so this is not observable. DONE is the
-- hidden key of an environment's set of these names copied or assigned.
local IS_LIB = { string = true, table = true, math = true }
local IS_GLOBAL = {}
for _, k in ipairs(GLOBALS) do IS_GLOBAL[k] = true end
local DONE = {}

local function done_set(env)
	local done = rawget(env, DONE)
	if not done then done = {}; rawset(env, DONE, done) end
	return done
end

local LAZY_LIBS = {
	__index = function(env, k)
		if IS_GLOBAL[k] then
			-- read once, then kept in the environment like a library copy
			local done = done_set(env)
			if done[k] then return nil end
			done[k] = true
			local v = k == "getmetatable" and usc_getmetatable or _G[k]
			rawset(env, k, v)
			return v
		end
		if not IS_LIB[k] or done_set(env)[k] then return nil end
		done_set(env)[k] = true
		local copy = copy_lib(k)
		rawset(env, k, copy)
		return copy
	end,
	__newindex = function(env, k, v)
		if IS_LIB[k] or IS_GLOBAL[k] then done_set(env)[k] = true end
		rawset(env, k, v)
	end,
}

-- A fresh environment for one Lua usc file.
local function environment()
	local env = new_table(0, 4)
	env.print = usc_print
	env.bd = read_only(M.module, "blockdiagram")
	env.require = usc_require
	return setmetatable(env, LAZY_LIBS)
end

-- The contents of the Lua usc file f (readable).
local function read_text(f)
	local k = known_file(f)
	if k and k.text then return k.text end
	local text, err = file.read(f)
	if not text then error(err, 0) end
	if k then k.text = text end
	return text
end

-- A new function of the main chunk of file f with contents text. Raises
-- the compiler's message for a file that does not compile. In a flatten,
-- a file loaded again is not parsed again: make() gives a new closure of
-- its chunk, so it is parsed twice (once as itself, once as a function
-- body), not once per mount.
local function chunk_of(f, text)
	local c = known_file(f)
	if c and c.compiled then
		if not c.make then
			-- The same block as the body of a vararg function, on the same
			-- lines (the head has no newline): it compiles exactly when the
			-- chunk does, and behaves the same. The "\n" ends a final comment.
			c.make = assert(loadstring("return function(...) " .. text .. "\nend", "@" .. f))
		end
		return c.make()
	end
	local chunk, err = loadstring(text, "@" .. f)
	if not chunk then error(err, 0) end
	if c then c.compiled = true end
	return chunk
end

local run_json, run_json_inline

-- Executes the Lua usc file f (already on the stack); returns its system.
local function run_lua(f)
	local text = read_text(f)
	local chunk = chunk_of(f, text)
	setfenv(chunk, environment())
	local t = chunk()
	if type(t) ~= "table" or not system.info(t) then
		diag.raise(diag.pos(f, nil), "the file does not return a system (return bd.system { ... })")
	end
	return t
end

-- The file and line of the innermost frame, from stack level `from` on
-- (of the caller), that runs a usc file being loaded; nil when none does.
local function innermost_usc_line(from)
	local loading = {}
	for _, f in ipairs(stack) do loading[f] = true end
	for level = from + 1, 64 do
		local info = debug.getinfo(level, "Sl")
		if not info then break end
		local src = info.source
		if src:sub(1, 1) == "@" and loading[src:sub(2)] and info.currentline > 0 then
			return src:sub(2), info.currentline
		end
	end
	return nil
end

-- The error handler of running a file: an error value that is no message
-- (error({}), error(nil); LuaJIT's "not enough memory" skips handlers, see
-- run) becomes the
-- diagnostic "FILE:LINE: error object is a table value" (diag.odd_error),
-- placed at the innermost line of a usc file being loaded where it was
-- raised (FILE:1 when there is none); anything else passes unchanged.
local function placed_odd_error(e)
	local odd = diag.odd_error(e)
	if not odd then return e end
	local file, line = innermost_usc_line(2)
	if not file then file, line = stack[#stack], 1 end
	local where = file .. ":" .. line
	return { level = "error", file = file, line = line, msg = odd, text = where .. ": " .. odd }
end

-- Loads the file f (normalized, readable): pushes it on the loading
-- stack, runs it, pops it. Errors propagate (the stack is unwound).
local function run(f)
	stack[#stack + 1] = f
	if M.on_file then M.on_file(f) end
	local runner = f:match("%.json$") and run_json or run_lua
	-- (Lua 5.1's xpcall passes no arguments)
	local ok, res = xpcall(function() return runner(f) end, placed_odd_error)
	stack[#stack] = nil
	if M.on_file then M.on_file(stack[#stack]) end
	if res == "not enough memory" then
		-- a memory error skips the handler: placed here, at the file, once
		-- what the file built is garbage
		res = nil
		collectgarbage()
		res = diag.make("error", diag.pos(f, nil), diag.odd_error("not enough memory"))
	end
	if not ok then error(res, 0) end
	return res
end

-- Mounts of a JSON system (object or array form) turned into the Lua form
-- (string keys named, integer keys unnamed); `load` entries are loaded.
local function json_mounts(f, subs, jpath, info)
	local out = {}
	info.mount_jpaths = {}
	local function mount(key, v, mp, allowed)
		if type(v) ~= "table" or v == json_write.null then
			diag.raise(diag.pos(f, nil, mp), "expected a system, got " .. (v == json_write.null and "null" or type(v)))
		end
		local sys
		if v.load ~= nil or allowed == "array" then
			for k in pairs(v) do
				local ok = k == "load" or (allowed == "array" and (k == "name" or k == "system"))
				if not ok then diag.raise(diag.pos(f, nil, mp .. "." .. tostring(k)), "unknown key '" .. tostring(k) .. "'") end
			end
			if v.load ~= nil and v.system ~= nil then
				diag.raise(diag.pos(f, nil, mp), "a mount needs exactly one of 'load' or 'system'")
			end
			if v.load ~= nil then
				if type(v.load) ~= "string" then
					diag.raise(diag.pos(f, nil, mp .. ".load"), "expected a string, got " .. json_write.typename(v.load))
				end
				local lf, err = find(v.load, f)
				if not lf then diag.raise(diag.pos(f, nil, mp .. ".load"), err) end
				local c = cycle(lf)
				if c then diag.raise(diag.pos(f, nil, mp .. ".load"), c) end
				sys = run(lf)
			elseif v.system ~= nil then
				sys = run_json_inline(f, v.system, mp .. ".system")
			else
				diag.raise(diag.pos(f, nil, mp), "a mount needs exactly one of 'load' or 'system'")
			end
		else
			sys = run_json_inline(f, v, mp)
		end
		out[key] = sys
	end
	if type(subs) ~= "table" or subs == json_write.null then return subs end
	if json_write.table_kind(subs) == "array" then
		local n = 0
		for i, m in ipairs(subs) do
			local mp = jpath .. "[" .. (i - 1) .. "]"
			if type(m) == "table" and m.name ~= nil then
				if type(m.name) ~= "string" then
					diag.raise(diag.pos(f, nil, mp .. ".name"), "expected a string, got " .. json_write.typename(m.name))
				end
				if info.mount_jpaths[m.name] then
					diag.raise(diag.pos(f, nil, mp .. ".name"), "duplicate mount '" .. m.name .. "'")
				end
				info.mount_jpaths[m.name] = mp
				mount(m.name, m, mp, "array")
			else
				n = n + 1
				info.mount_jpaths[n] = mp
				mount(n, m, mp, "array")
			end
		end
	else
		for k, v in pairs(subs) do
			info.mount_jpaths[k] = jpath .. "." .. k
			mount(k, v, jpath .. "." .. k, "object")
		end
	end
	return out
end

-- An inline JSON system at jpath of file f, marked as such.
run_json_inline = function(f, t, jpath)
	if type(t) ~= "table" or t == json_write.null then
		diag.raise(diag.pos(f, nil, jpath), "expected a system, got " .. (t == json_write.null and "null" or type(t)))
	end
	local info = { file = f, json = true, jbase = jpath }
	local copy = {}
	for k, v in pairs(t) do copy[k] = v end
	if t.subsystems ~= nil then
		copy.subsystems = json_mounts(f, t.subsystems, jpath .. ".subsystems", info)
	end
	system.mark(copy, info)
	system.normalize(copy, { file = f, json = true, jbase = jpath, lbase = "", shallow = true })
	return copy
end

run_json = function(f)
	local v, err = json_read.read_file(f)
	if err then diag.raise(nil, err) end
	return run_json_inline(f, v, "$")
end

-- Raises msg at the usc code that called bd.load: the innermost frame of a
-- file being loaded. After a tail call (`return bd.load(...)`) no frame of
-- that file is left on the stack: then the file being run, line 1. Never a
-- position inside the runtime's own Lua files.
local function raise_at_caller(msg)
	local file, line = innermost_usc_line(3)
	if file then error(file .. ":" .. line .. ": " .. msg, 0) end
	local f = M.current_file()
	error((f and (f .. ":1: ") or "") .. msg, 0)
end

-- bd.load(path): loads relative to the calling file, then the usc path.
-- Raises "cannot find ..." / "include cycle: ..." at the caller's line.
function M.load(path)
	if type(path) ~= "string" then raise_at_caller("bd.load: expected a file name, got " .. type(path)) end
	local f, err = find(path, M.current_file())
	if not f then raise_at_caller(err) end
	local c = cycle(f)
	if c then raise_at_caller(c) end
	return run(f)
end

-- Loads a file named on the command line (path as given, normalized).
function M.load_root(path)
	local f = M.normalize(path)
	local problem = unreadable(f)
	if problem == "missing" then diag.raise(nil, "cannot find usc file '" .. path .. "'") end
	if problem then diag.raise(nil, problem) end
	return run(f)
end

return M
