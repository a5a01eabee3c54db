-- ubx/value.lua: writes a Lua value into C data of a reflected ubx type,
-- checked against the type (field names, array lengths, number ranges,
-- string lengths), resolving "#block" references to block pointers.
--
-- Every check failure raises error(VALUE_ERROR) where VALUE_ERROR is a table
-- { value_error = "message" } so that callers can add the element's place;
-- the message names the path inside the value ("chain0[2].b").
local ffi = require("ffi")
local core = require("ubx.core")
local C = core.C

local M = {}

local UBX_TYPE_STRUCT = 2

-- Integer types and their ranges. Lua numbers are doubles: 64-bit bounds
-- are the nearest doubles, which is what a Lua value can express anyway.
local INT_RANGES = {
  ["int8_t"] = { -128, 127 }, ["uint8_t"] = { 0, 255 },
  ["signed char"] = { -128, 127 }, ["unsigned char"] = { 0, 255 },
  ["int16_t"] = { -32768, 32767 }, ["uint16_t"] = { 0, 65535 },
  ["short"] = { -32768, 32767 }, ["unsigned short"] = { 0, 65535 },
  ["int32_t"] = { -2147483648, 2147483647 }, ["uint32_t"] = { 0, 4294967295 },
  ["int"] = { -2147483648, 2147483647 }, ["unsigned int"] = { 0, 4294967295 },
  ["int64_t"] = { -2 ^ 63, 2 ^ 63 }, ["uint64_t"] = { 0, 2 ^ 64 },
  ["long"] = { -2 ^ 63, 2 ^ 63 }, ["unsigned long"] = { 0, 2 ^ 64 },
  ["long long"] = { -2 ^ 63, 2 ^ 63 }, ["unsigned long long"] = { 0, 2 ^ 64 },
  ["size_t"] = { 0, 2 ^ 64 }, ["ssize_t"] = { -2 ^ 63, 2 ^ 63 },
}
local FLOAT_TYPES = { ["float"] = true, ["double"] = true }
local FLT_MAX = 3.4028234663852886e38
local BLOCK_PTR = "ubx_block_t*"

local function fail(fmt, ...)
  error({ value_error = string.format(fmt, ...) }, 0)
end

-- How a value reads in an error message.
local function describe(v)
  if type(v) == "string" then return string.format("string %q", v) end
  if type(v) == "table" then return "table" end
  return type(v) .. " " .. tostring(v)
end
M.describe = describe

-- Whether t is a non-empty Lua array (keys exactly 1..n).
local function is_array(t)
  local n = #t
  if n == 0 then return false end
  local count = 0
  for _ in pairs(t) do count = count + 1 end
  return count == n
end
M.is_array = is_array

local function is_block_ptr(name)
  return (name:gsub("%s", "")) == BLOCK_PTR
end
M.is_block_ptr = is_block_ptr

-- A per-node cache of reflected types: name -> { t = ubx_type_t*, size,
-- struct = bool, fields = { name -> field }, field_names = "a, b" }.
-- Raises a value error for a type the node does not know.
local function type_info(ctx, name)
  local cache = ctx.types
  local ti = cache[name]
  if ti then return ti end
  if is_block_ptr(name) then
    ti = { name = BLOCK_PTR, size = ffi.sizeof("void *"), ptr = true }
  else
    local t = C.ubx_type_get(ctx.node, name)
    if t == nil then fail("unknown type '%s' (is its module imported?)", name) end
    ti = { name = name, size = tonumber(t.size), struct = (t.type_class == UBX_TYPE_STRUCT) }
    if ti.struct then
      ti.fields, ti.order = {}, {}
      for i = 0, tonumber(t.num_fields) - 1 do
        local f = t.fields[i]
        local fname = ffi.string(f.name)
        ti.fields[fname] = { name = fname, type_name = ffi.string(f.type_name),
                             offset = tonumber(f.offset), len = tonumber(f.len) }
        ti.order[#ti.order + 1] = fname
        if is_block_ptr(ti.fields[fname].type_name) then ti.has_block_ptr = true end
      end
      ti.field_names = table.concat(ti.order, ", ")
    elseif INT_RANGES[name] or FLOAT_TYPES[name] or name == "bool" or name == "char" then
      ti.ctype = ffi.typeof(name .. " *")
    else
      local ok, ct = pcall(ffi.typeof, name .. " *")
      if not ok then fail("type '%s' has no Lua representation", name) end
      ti.ctype = ct
    end
  end
  cache[name] = ti
  return ti
end
M.type_info = type_info

-- Writes a scalar of a basic type at p.
local function put_basic(ti, p, v, path)
  local name = ti.name
  if name == "bool" then
    if type(v) == "boolean" then
      v = v and 1 or 0
    elseif v ~= 0 and v ~= 1 then
      fail("%s: boolean expected, got %s", path, describe(v))
    end
  elseif type(v) ~= "number" then
    fail("%s: number expected for type '%s', got %s", path, name, describe(v))
  elseif v ~= v or v == math.huge or v == -math.huge then
    fail("%s: finite number expected, got %s", path, tostring(v))
  end
  if name == "float" and (v > FLT_MAX or v < -FLT_MAX) then
    fail("%s: %s out of range of type 'float'", path, tostring(v))
  end
  local range = INT_RANGES[name] or (name == "char" and { -128, 255 })
  if range then
    if v ~= math.floor(v) then fail("%s: integer expected for type '%s', got %s", path, name, tostring(v)) end
    if v < range[1] or v > range[2] or (range[2] >= 2 ^ 63 and v >= range[2]) then
      fail("%s: %s out of range of type '%s'", path, tostring(v), name)
    end
  end
  ffi.cast(ti.ctype, p)[0] = v
end

local put

-- Writes `len` elements (an array field or value) of type ti at p; v is a
-- string for char, an array table otherwise (a scalar fills one element).
local function put_array(ctx, ti, len, p, v, path)
  if ti.name == "char" and not ti.struct then
    if type(v) ~= "string" then fail("%s: string expected, got %s", path, describe(v)) end
    if #v >= len then fail("%s: string of at most %d characters expected, got %d", path, len - 1, #v) end
    ffi.copy(p, v)
    return
  end
  if type(v) ~= "table" or (next(v) ~= nil and not is_array(v)) then
    fail("%s: array of at most %d values expected, got %s", path, len, describe(v))
  end
  if #v > len then fail("%s: at most %d values expected, got %d", path, len, #v) end
  for i = 1, #v do
    put(ctx, ti, p + (i - 1) * ti.size, v[i], path .. "[" .. i .. "]")
  end
end

-- Writes one element of type ti at p (a uint8_t pointer).
put = function(ctx, ti, p, v, path)
  if ti.ptr then
    if type(v) ~= "string" or v:sub(1, 1) ~= "#" then
      fail("%s: block reference \"#name\" expected, got %s", path, describe(v))
    end
    local b = ctx.resolve_block(v:sub(2))
    if b == nil then fail("%s: unresolved block reference '%s'", path, v) end
    ffi.cast("ubx_block_t **", p)[0] = b
  elseif ti.struct then
    if type(v) ~= "table" or is_array(v) then
      fail("%s: table with the fields of '%s' expected (%s), got %s", path, ti.name, ti.field_names, describe(v))
    end
    for k, fv in pairs(v) do
      local f = ti.fields[k]
      if f then
        local sub = path .. "." .. k
        local fti = type_info(ctx, f.type_name)
        if f.len == 1 and not (fti.name == "char" and not fti.struct) then
          put(ctx, fti, p + f.offset, fv, sub)
        else
          put_array(ctx, fti, f.len, p + f.offset, fv, sub)
        end
      elseif not (k == "measure" and ti.has_block_ptr) then
        -- `measure` of old trigger chain entries is obsolete: ignored.
        fail("%s: unknown field '%s' of '%s' (fields: %s)", path, tostring(k), ti.name, ti.field_names)
      end
    end
  else
    put_basic(ti, p, v, path)
  end
end

-- A zeroed buffer of n bytes, the same one for every value: encode's
-- result is copied by ubx_config_set before the next value is encoded, and
-- a buffer per config value was most of what configuring allocates.
local scratch, scratch_size = nil, 0
local function scratch_buffer(n)
  if n > scratch_size then
    scratch_size = math.max(n, 2 * scratch_size, 256)
    scratch = ffi.new("uint8_t[?]", scratch_size)
  else
    ffi.fill(scratch, n)
  end
  return scratch
end

-- Encodes a config value of type `type_name` into a buffer that is valid
-- until the next encode (copy it out first: ubx_config_set does).
-- Returns the buffer (cdata) and element count; a char config takes a Lua
-- string (its NUL counted), a table array gives that many elements,
-- anything else one; {} gives 0 elements.
-- ctx = { node = ubx_node_t*, types = {}, resolve_block = fn(fqn) -> ubx_block_t* }.
-- Raises a value error on any mismatch.
function M.encode(ctx, type_name, v, path)
  local ti = type_info(ctx, type_name)
  if ti.name == "char" and not ti.struct then
    if type(v) ~= "string" then fail("%s: string expected, got %s", path, describe(v)) end
    local buf = scratch_buffer(#v + 1)
    ffi.copy(buf, v)
    return buf, #v + 1
  end
  local elems
  if type(v) == "table" and next(v) == nil then
    return nil, 0
  elseif type(v) == "table" and is_array(v) then
    elems = v
  else
    -- one element: no table around it
    local buf = scratch_buffer(ti.size)
    put(ctx, ti, buf, v, path)
    return buf, 1
  end
  local buf = scratch_buffer(#elems * ti.size)
  for i = 1, #elems do
    put(ctx, ti, buf + (i - 1) * ti.size, elems[i], path .. "[" .. i .. "]")
  end
  return buf, #elems
end

return M
