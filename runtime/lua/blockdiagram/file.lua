-- Reading the files a model is made of (usc files, .json models,
-- catalogs): only regular files, and at most MAX_BYTES of them. A FIFO
-- would block the reader for ever and /dev/zero fill the memory, so what a
-- file is gets looked up (statx, through the FFI under LuaJIT) before it is
-- opened. Limits and messages: docs/launcher.md, "Limits".
local M = {}

-- The largest file read (16 MiB): a system of ~400,000 blocks as JSON.
M.MAX_BYTES = 16 * 1024 * 1024

-- statx(2): its struct is the same on every Linux architecture (unlike
-- struct stat), so it can be declared here. nil without the FFI (plain
-- Lua 5.1) or without statx (glibc < 2.28): then files are only opened.
local statx = (function()
	local ok, ffi = pcall(require, "ffi")
	if not ok then return nil end
	ok = pcall(ffi.cdef, [[
		struct ubx_bd_statx {
			uint32_t mask, blksize; uint64_t attributes;
			uint32_t nlink, uid, gid; uint16_t mode, spare0;
			uint64_t ino, size, blocks, attributes_mask;
			uint8_t rest[192];
		};
		int statx(int dirfd, const char *path, int flags, unsigned int mask, struct ubx_bd_statx *buf);
	]])
	if not ok or not pcall(function() return ffi.C.statx end) then return nil end
	local buf = ffi.new("struct ubx_bd_statx")
	local AT_FDCWD, STATX_TYPE, STATX_SIZE = -100, 0x1, 0x200
	return function(path)
		if ffi.C.statx(AT_FDCWD, path, 0, STATX_TYPE + STATX_SIZE, buf) ~= 0 then return nil end
		return buf.mode, tonumber(buf.size)
	end
end)()

local KINDS = { [0x4000] = "directory", [0x1000] = "FIFO", [0x2000] = "character device",
	[0x6000] = "block device", [0xC000] = "socket" }

-- What path is: "file" (a regular file, and its size when known),
-- "directory", "missing" (nothing there, or nothing readable), or a kind
-- that is not read: "FIFO", "character device", "block device", "socket".
-- Never opens anything but a regular file or a directory.
function M.kind(path)
	if statx then
		local mode, size = statx(path)
		if not mode then return "missing" end
		local fmt = mode - mode % 0x1000
		if fmt == 0x8000 then
			local h = io.open(path, "rb")
			if not h then return "missing" end
			h:close()
			return "file", size
		end
		return KINDS[fmt] or "special file"
	end
	local h = io.open(path, "rb")
	if not h then return "missing" end
	local size = h:seek("end")
	h:close()
	local d = io.open(path .. "/", "rb")
	if d then d:close(); return "directory" end
	return "file", size
end

-- The problem of reading a file of this kind and size ("not a regular
-- file", "larger than ..."), or nil when it can be read. The words are
-- the TypeScript reader's too (docs/launcher.md, "Limits").
function M.problem(kind, size)
	if kind == "file" then
		if size and size > M.MAX_BYTES then
			return "larger than " .. M.MAX_BYTES .. " bytes (the limit for usc and JSON files)"
		end
		return nil
	end
	if kind == "missing" then return "cannot open the file" end
	return "not a regular file"
end

-- The contents of the file path. Returns the text, or nil and
-- "PATH: problem" (cannot open, not a regular file, larger than
-- MAX_BYTES); reads at most MAX_BYTES + 1 bytes whatever the file is.
function M.read(path)
	local kind, size = M.kind(path)
	local problem = M.problem(kind, size)
	if problem then return nil, path .. ": " .. problem end
	local h, err = io.open(path, "rb")
	if not h then return nil, err end
	local text = h:read(M.MAX_BYTES + 1) or ""
	h:close()
	if #text > M.MAX_BYTES then return nil, path .. ": " .. M.problem("file", #text) end
	return text
end

return M
