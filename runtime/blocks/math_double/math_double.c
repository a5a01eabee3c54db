/* math_double.c: ubx/math_double, a cblock computing y = mul * func(x) + add element-wise. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <ubx/block.h>

#include "../common/blkcfg.h"

typedef double (*math_fn)(double);

/* lgamma() writes the global signgam: the reentrant variant keeps blocks in
 * different threads apart. */
static double math_lgamma(double x)
{
	int sign;

	return lgamma_r(x, &sign);
}

/* The functions `func` may name: one-argument functions of math.h, "abs"
 * being an alias of fabs (docs/std-blocks-notes.md). X(name, function):
 * expanded into the lookup table and the config's declared one_of. */
/* clang-format off */
#define MATH_FUNCS(X)                                                                              \
	X(abs, fabs) X(acos, acos) X(acosh, acosh) X(asin, asin) X(asinh, asinh) X(atan, atan)     \
	X(atanh, atanh) X(cbrt, cbrt) X(ceil, ceil) X(cos, cos) X(cosh, cosh) X(erf, erf)          \
	X(erfc, erfc) X(exp, exp) X(exp2, exp2) X(expm1, expm1) X(fabs, fabs) X(floor, floor)      \
	X(j0, j0) X(j1, j1) X(lgamma, math_lgamma) X(log, log) X(log10, log10) X(log1p, log1p)     \
	X(log2, log2) X(logb, logb) X(nearbyint, nearbyint) X(rint, rint) X(round, round)         \
	X(sin, sin) X(sinh, sinh) X(sqrt, sqrt) X(tan, tan) X(tanh, tanh) X(tgamma, tgamma)        \
	X(trunc, trunc) X(y0, y0) X(y1, y1)
/* clang-format on */

#define MATH_FUNC_ENTRY(name, fn) { #name, fn },
#define MATH_FUNC_NAME(name, fn) #name,

static const struct {
	const char *name;
	math_fn fn;
} math_funcs[] = { MATH_FUNCS(MATH_FUNC_ENTRY) };

static const char *const math_func_names[] = { MATH_FUNCS(MATH_FUNC_NAME) NULL };

struct math_info {
	ubx_port_t *x_port;
	ubx_port_t *y_port;
	math_fn fn;
	size_t len;
	double *mul; /* len each, one allocation */
	double *add;
	double *buf;
};

static const ubx_proto_config_t math_configs[] = {
	{ .name = "func", .doc = "math.h function: sin, cos, tan, exp, log, sqrt, abs, floor, ceil, ...", .type_name = "char", .min = 1, .attrs = UBX_CONFIG_CONST, .checks = UBX_CHECKS({ .kind = UBX_CHECK_ONE_OF, .values = math_func_names }) },
	{ .name = "data_len", .doc = "array length of x and y (default 1)", .type_name = "long", .max = 1, .attrs = UBX_CONFIG_CONST, .def = "1" },
	{ .name = "mul", .doc = "factor after func: one for all elements or data_len (default 1)", .type_name = "double", .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len")) },
	{ .name = "add", .doc = "offset after mul: one for all elements or data_len (default 0)", .type_name = "double", .len_config = "data_len", .checks = UBX_CHECKS(UBX_LEN_ONE_OR("data_len")) },
	{ 0 },
};

static const ubx_proto_port_t math_ports[] = {
	{ .name = "x", .doc = "argument", .in_type_name = "double", .in_len = 1, .len_config = "data_len" },
	{ .name = "y", .doc = "mul * func(x) + add", .out_type_name = "double", .out_len = 1, .len_config = "data_len" },
	{ 0 },
};

/* The function called `name`, NULL when there is none. */
static math_fn math_fn_lookup(const char *name)
{
	for (size_t i = 0; i < UBX_ARRAY_LEN(math_funcs); i++) {
		if (strcmp(math_funcs[i].name, name) == 0)
			return math_funcs[i].fn;
	}
	return NULL;
}

/* Resolves func once, so that step calls through a pointer. Fails with
 * UBX_ECONFIG_VALUE (logged) for an unknown function, the (logged) config
 * errors of blkcfg, or UBX_ENOMEM. */
static int math_init(ubx_block_t *b)
{
	struct math_info *inf;
	double *v;
	char func[32];
	math_fn fn;
	size_t len;
	long n = blkcfg_string(b, "func", func, sizeof(func));
	int ret;

	if (n < 0)
		return (int)n;
	fn = math_fn_lookup(func);
	if (!fn) {
		ubx_err(b, "config func: unknown function '%s' (expected sin, cos, tan, exp, log, "
			   "sqrt, abs, floor, ceil, ... see docs/std-blocks-notes.md)",
			func);
		return UBX_ECONFIG_VALUE;
	}
	inf = blkcfg_alloc_dvecs(b, sizeof(*inf), 3, &len, &v, &ret);
	if (!inf)
		return ret;
	inf->fn = fn;
	inf->len = len;
	inf->mul = v;
	inf->add = inf->mul + len;
	inf->buf = inf->add + len;
	ret = blkcfg_dvec(b, "mul", 1.0, 0, inf->mul, len);
	if (!ret)
		ret = blkcfg_dvec(b, "add", 0.0, 0, inf->add, len);
	inf->x_port = ubx_port_get(b, "x");
	inf->y_port = ubx_port_get(b, "y");
	if (ret) {
		free(inf);
		return ret;
	}
	b->private_data = inf;
	return UBX_OK;
}

/* Writes only when new input arrived, as many elements as were read. */
static void math_step(ubx_block_t *b)
{
	struct math_info *inf = b->private_data;
	long n = ubx_port_read(inf->x_port, inf->buf, inf->len);

	if (n <= 0)
		return;
	for (long i = 0; i < n; i++)
		inf->buf[i] = inf->mul[i] * inf->fn(inf->buf[i]) + inf->add[i];
	ubx_port_write(inf->y_port, inf->buf, (size_t)n);
}

static const ubx_proto_t math_proto = {
	.name = "ubx/math_double",
	.doc = "y = mul * func(x) + add, element-wise, func a one-argument math.h function",
	.license = "BSD-3-Clause",
	.kind = UBX_BLOCK_CBLOCK,
	.ports = math_ports,
	.configs = math_configs,
	.init = math_init,
	.step = math_step,
	.cleanup = blkcfg_free_private,
};

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_proto_register(nd, &math_proto);
}
