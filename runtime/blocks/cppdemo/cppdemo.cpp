// cppdemo.cpp: ubx/cppdemo, a block written in C++ against the C headers: bar = foo * gain, and the last inputs as a struct cpp_demo_type.
//
// What a C++ block needs (README "Add a block"): <ubx/block.h> declares
// the API extern "C"; the prototype tables are plain aggregates, written
// with C++20 designated initializers in the members' declaration order
// (ubx_proto_t's hooks: init, start, stop, cleanup, step); the module
// entry point is UBX_MODULE_EXPORT int ubx_module_init, outside any
// namespace. No C++ exception may cross into the C core: init catches
// everything, and the other hooks are noexcept. The block's state is a
// class, made in init and deleted in cleanup; step only computes on memory
// it already has.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <new>
#include <stdexcept>

#include <ubx/block.h>

#include "cpp_demo_type.h"

namespace
{

class CppDemo
{
      public:
	// Reads the configs; throws std::invalid_argument for a gain that is
	// not a finite number >= 0 (init logs it).
	explicit CppDemo(ubx_block_t *b)
	    : foo_(ubx_port_get(b, "foo")), bar_(ubx_port_get(b, "bar")), demo_port_(ubx_port_get(b, "demo"))
	{
		const double *gain;

		if (ubx_config_get_double(b, "test_conf", &gain) > 0)
			gain_ = *gain;
		if (!std::isfinite(gain_) || gain_ < 0)
			throw std::invalid_argument("test_conf");
		std::strncpy(demo_.id, b->name, sizeof(demo_.id) - 1);
	}

	void start() noexcept
	{
		count_ = 0;
		demo_.data.fill(0);
	}

	// Step path: one read, two writes, no allocation.
	void step() noexcept
	{
		unsigned int x;

		if (ubx_port_read_uint(foo_, &x, 1) != 1)
			return;
		double y = std::min(static_cast<double>(x) * gain_, static_cast<double>(kMaxOut));
		unsigned int out = static_cast<unsigned int>(std::lround(y));

		ubx_port_write_uint(bar_, &out, 1);
		demo_.data[count_++ % demo_.data.size()] = x;
		write_demo();
	}

	double gain() const noexcept
	{
		return gain_;
	}

      private:
	static constexpr unsigned int kMaxOut = 4294967295u;

	// The C struct of the port, from the C++ state.
	void write_demo() noexcept
	{
		struct cpp_demo_type t;

		std::memcpy(t.id, demo_.id, sizeof(t.id));
		std::copy(demo_.data.begin(), demo_.data.end(), t.data);
		ubx_port_write(demo_port_, &t, 1);
	}

	struct {
		char id[16] = {};
		std::array<uint32_t, UBX_MEMBER_LEN(struct cpp_demo_type, data)> data{};
	} demo_;
	ubx_port_t *foo_, *bar_, *demo_port_;
	double gain_ = 1.0;
	unsigned long count_ = 0;
};

CppDemo *state(ubx_block_t *b)
{
	return static_cast<CppDemo *>(b->private_data);
}

const ubx_proto_check_t gain_checks[] = {
	{ .kind = UBX_CHECK_RANGE, .flags = UBX_CHECK_MIN, .min = 0 },
	{},
};

const ubx_proto_config_t cppdemo_configs[] = {
	{ .name = "test_conf", .doc = "gain: bar = foo * test_conf, rounded (default 1)", .type_name = "double", .max = 1, .def = "1", .checks = gain_checks },
	{},
};

const ubx_proto_port_t cppdemo_ports[] = {
	{ .name = "foo", .doc = "input", .in_type_name = "unsigned int", .in_len = 1 },
	{ .name = "bar", .doc = "foo * test_conf, rounded (at most the type's maximum)", .out_type_name = "unsigned int", .out_len = 1 },
	{ .name = "demo", .doc = "the block's name and its last 256 inputs", .out_type_name = "struct cpp_demo_type", .out_len = 1 },
	{},
};

const ubx_field_t cpp_demo_fields[] = {
	UBX_FIELD_ARRAY(struct cpp_demo_type, id, "char"),
	UBX_FIELD_ARRAY(struct cpp_demo_type, data, "uint32_t"),
};

const ubx_type_t cpp_demo_type_info = UBX_STRUCT_TYPE(struct cpp_demo_type, "struct cpp_demo_type", cpp_demo_fields,
	"ubx/cppdemo's output: the block's name and its last 256 inputs");

// Fails with UBX_ENOMEM, or UBX_ECONFIG_VALUE (logged) for a bad gain.
int cppdemo_init(ubx_block_t *b)
{
	try {
		b->private_data = new CppDemo(b);
		return UBX_OK;
	} catch (const std::bad_alloc &) {
		return UBX_ENOMEM;
	} catch (const std::exception &e) {
		ubx_err(b, "config %s: expected a finite number >= 0", e.what());
		return UBX_ECONFIG_VALUE;
	} catch (...) {
		return UBX_EBLOCK_INIT;
	}
}

int cppdemo_start(ubx_block_t *b) noexcept
{
	state(b)->start();
	return UBX_OK;
}

void cppdemo_step(ubx_block_t *b) noexcept
{
	state(b)->step();
}

void cppdemo_cleanup(ubx_block_t *b) noexcept
{
	delete state(b);
	b->private_data = nullptr;
}

const ubx_proto_t cppdemo_proto = {
	.name = "ubx/cppdemo",
	.doc = "a block written in C++ (microblx's cppdemo): bar = foo * test_conf, and its last inputs on demo",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = cppdemo_ports,
	.configs = cppdemo_configs,
	.init = cppdemo_init,
	.start = cppdemo_start,
	.cleanup = cppdemo_cleanup,
	.step = cppdemo_step,
};

} // namespace

// struct cpp_demo_type needs char and uint32_t: stdtypes first.
UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	int ret = ubx_type_register(nd, &cpp_demo_type_info);

	return ret ? ret : ubx_proto_register(nd, &cppdemo_proto);
}
