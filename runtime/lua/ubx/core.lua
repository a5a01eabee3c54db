-- ubx/core.lua: the FFI binding of libubx: declares the generated FFI-clean
-- header (ubx_cdef.h) once and hands out the library namespace.
--
-- The header is the build's preprocessed ubx.h, so these are the real
-- declarations. Its path comes from the C host (ubx_launch_host.cdef) or
-- $UBX_CDEF. The symbols are resolved in the process (the launcher links
-- libubx), or from $UBX_LIB when set (plain luajit running these modules).
local ffi = require("ffi")

local M = { ffi = ffi }

-- Returns the header path. Raises an error naming where it looked when none.
local function cdef_path()
  local host = rawget(_G, "ubx_launch_host")
  local path = os.getenv("UBX_CDEF") or (host and host.cdef)
  if not path then
    error("ubx.core: no FFI header: set UBX_CDEF to <build>/lib/ubx/ubx_cdef.h")
  end
  return path
end

-- Reads and declares the header. Raises an error when it cannot be read or
-- does not parse (the message names the file).
local function declare()
  local path = cdef_path()
  local f, err = io.open(path, "r")
  if not f then error("ubx.core: cannot read " .. tostring(err)) end
  local text = f:read("*a")
  f:close()
  -- Preprocessor line markers are not C: drop them.
  text = text:gsub("\n#[^\n]*", "\n"):gsub("^#[^\n]*", "")
  local ok, perr = pcall(ffi.cdef, text)
  if not ok then error("ubx.core: " .. path .. ": " .. tostring(perr)) end
  -- The catalog string is malloc'ed by the core and freed by us.
  pcall(ffi.cdef, "void free(void *ptr);")
end

-- The namespace that holds the ubx_* symbols: the process itself, else $UBX_LIB.
local function library()
  if pcall(function() return ffi.C.ubx_node_create end) then return ffi.C end
  local lib = os.getenv("UBX_LIB")
  if lib then return ffi.load(lib, true) end
  error("ubx.core: libubx symbols not found in the process and UBX_LIB is not set")
end

declare()
M.C = library()
local C = M.C

-- Locks the process's memory, present and future (mlockall MCL_CURRENT |
-- MCL_FUTURE: no page fault on a real-time thread's path). Returns true, or
-- nil and the reason (a memlock limit too small, no privilege).
function M.mlockall()
  pcall(ffi.cdef, "int mlockall(int flags); char *strerror(int errnum);")
  if ffi.C.mlockall(1 + 2) == 0 then return true end
  return nil, ffi.string(ffi.C.strerror(ffi.errno()))
end

-- The text of an error code.
function M.strerror(code)
  return ffi.string(C.ubx_strerror(code))
end

-- The node's detail of its last failure ("" before any).
function M.last_error(nd)
  local p = C.ubx_node_last_error(nd)
  return p ~= nil and ffi.string(p) or ""
end

-- The config of a block the node's last failure is about ("" none).
function M.last_error_config(nd)
  local p = C.ubx_node_last_error_config(nd)
  return p ~= nil and ffi.string(p) or ""
end

-- The text of a failed core call on node nd: the node's detail of its last
-- failure (every failing core call that names a block, config, port or
-- module records one; lookups record nothing), else the code's text.
function M.why(nd, code)
  local detail = M.last_error(nd)
  if detail ~= "" then return detail end
  return M.strerror(code)
end

-- A C string as a Lua string; nil for NULL.
function M.str(p)
  if p == nil then return nil end
  return ffi.string(p)
end

-- The node's address as a Lua number, for the C host functions.
function M.addr(nd)
  return tonumber(ffi.cast("uintptr_t", nd))
end

-- A new node; on failure returns nil and the error text.
function M.node_create(name)
  local err = ffi.new("int[1]")
  local nd = C.ubx_node_create(name, err)
  if nd == nil then return nil, M.strerror(err[0]) end
  return nd
end

-- The block catalog of the node's loaded modules as JSON text; nil and the
-- reason when the core cannot produce it.
function M.catalog_json(nd)
  local p = C.ubx_node_catalog_json(nd)
  if p == nil then return nil, "the core could not produce the block catalog" end
  local s = ffi.string(p)
  C.free(p)
  return s
end

return M
