/* test_math_double.c: ubx/math_double computes mul*func(x)+add for known values between real buffers. */
#include <math.h>
#include <stdio.h>

#include "../common/blocktest.h"

static const char *const modules[] = { "math_double", NULL };

/* A started math block `func` over n elements, with its in and out buffers. */
static ubx_block_t *math_rig(ubx_node_t *nd, const char *func, long n, const double *mul,
	const double *add, ubx_block_t **in, ubx_block_t **out)
{
	char name[64];
	ubx_block_t *m;

	snprintf(name, sizeof(name), "m_%s", func);
	m = bt_block(nd, "ubx/math_double", name);
	snprintf(name, sizeof(name), "in_%s", func);
	*in = bt_buffer(nd, name, "double", n, 2);
	snprintf(name, sizeof(name), "out_%s", func);
	*out = bt_buffer(nd, name, "double", n, 2);
	bt_set_str(m, "func", func);
	bt_set_int(m, "data_len", n);
	if (mul)
		bt_set_doubles(m, "mul", mul, 1);
	if (add)
		bt_set_doubles(m, "add", add, 1);
	bt_connect(m, "x", *in);
	bt_connect(m, "y", *out);
	bt_run(m);
	return m;
}

/* func over three inputs against the expected outputs. */
static void check_func(ubx_node_t *nd, const char *func, const double *mul, const double *add,
	const double x[3], const double expect[3])
{
	ubx_block_t *in, *out;
	ubx_block_t *m = math_rig(nd, func, 3, mul, add, &in, &out);
	double y[3];

	bt_buffer_write(in, "double", x, 3);
	BT_OK(ubx_cblock_step(m));
	BT_CHECK(bt_buffer_read(out, "double", y, 3) == 3);
	for (int i = 0; i < 3; i++) {
		if (fabs(y[i] - expect[i]) > 1e-12)
			bt_fail(__FILE__, __LINE__, "%s(%g): got %.17g, expected %.17g", func, x[i], y[i],
				expect[i]);
	}
}

static void test_known_values(ubx_node_t *nd)
{
	static const double two = 2.0, one = 1.0, minus = -1.0;
	const double pi = acos(-1.0);

	check_func(nd, "sin", &two, &one, (const double[]){ 0.0, pi / 2, pi / 6 },
		(const double[]){ 1.0, 3.0, 2.0 });
	check_func(nd, "cos", NULL, NULL, (const double[]){ 0.0, pi, pi / 3 },
		(const double[]){ 1.0, -1.0, 0.5 });
	check_func(nd, "sqrt", NULL, &minus, (const double[]){ 4.0, 9.0, 0.25 },
		(const double[]){ 1.0, 2.0, -0.5 });
	check_func(nd, "exp", NULL, NULL, (const double[]){ 0.0, 1.0, log(5.0) },
		(const double[]){ 1.0, exp(1.0), 5.0 });
	check_func(nd, "log", NULL, NULL, (const double[]){ 1.0, exp(2.0), 0.5 },
		(const double[]){ 0.0, 2.0, -log(2.0) });
	check_func(nd, "abs", NULL, NULL, (const double[]){ -3.5, 0.0, 2.0 },
		(const double[]){ 3.5, 0.0, 2.0 });
	check_func(nd, "floor", NULL, NULL, (const double[]){ -1.5, 1.5, 2.0 },
		(const double[]){ -2.0, 1.0, 2.0 });
	check_func(nd, "ceil", NULL, NULL, (const double[]){ -1.5, 1.5, 2.0 },
		(const double[]){ -1.0, 2.0, 2.0 });
	check_func(nd, "tan", NULL, NULL, (const double[]){ 0.0, pi / 4, -pi / 4 },
		(const double[]){ 0.0, 1.0, -1.0 });
	check_func(nd, "lgamma", NULL, NULL, (const double[]){ 1.0, 2.0, 4.0 },
		(const double[]){ 0.0, 0.0, log(6.0) });
}

/* Every name of func is its own function (a table row pointing at the
 * neighbour's would pass the tests above): each against libm at a point
 * inside its domain where it differs from every other function there. */
static double lgamma_of(double x)
{
	int sign;

	return lgamma_r(x, &sign);
}

static void test_every_function(void)
{
	static const char *const mods[] = { "math_double", NULL };
	ubx_node_t *nd = bt_node(mods); /* its own: math_rig names blocks after func */
	static const struct {
		const char *name;
		double (*fn)(double);
		double x;
	} funcs[] = {
		{ "abs", fabs, -0.7 },
		{ "acos", acos, 0.3 },
		{ "acosh", acosh, 1.7 },
		{ "asin", asin, 0.3 },
		{ "asinh", asinh, 0.3 },
		{ "atan", atan, 0.3 },
		{ "atanh", atanh, 0.3 },
		{ "cbrt", cbrt, 0.3 },
		{ "ceil", ceil, 0.3 },
		{ "cos", cos, 0.3 },
		{ "cosh", cosh, 0.3 },
		{ "erf", erf, 0.3 },
		{ "erfc", erfc, 0.3 },
		{ "exp", exp, 0.3 },
		{ "exp2", exp2, 0.3 },
		{ "expm1", expm1, 0.3 },
		{ "fabs", fabs, -0.3 },
		{ "floor", floor, -0.3 },
		{ "j0", j0, 0.3 },
		{ "j1", j1, 0.3 },
		{ "lgamma", lgamma_of, 0.3 },
		{ "log", log, 0.3 },
		{ "log10", log10, 0.3 },
		{ "log1p", log1p, 0.3 },
		{ "log2", log2, 0.3 },
		{ "logb", logb, 0.3 },
		{ "nearbyint", nearbyint, 2.5 },
		{ "rint", rint, 2.5 },
		{ "round", round, 2.5 },
		{ "sin", sin, 0.3 },
		{ "sinh", sinh, 0.3 },
		{ "sqrt", sqrt, 0.3 },
		{ "tan", tan, 0.3 },
		{ "tanh", tanh, 0.3 },
		{ "tgamma", tgamma, 0.3 },
		{ "trunc", trunc, -1.7 },
		{ "y0", y0, 0.3 },
		{ "y1", y1, 0.3 },
	};

	for (size_t k = 0; k < sizeof(funcs) / sizeof(funcs[0]); k++) {
		ubx_block_t *in, *out;
		ubx_block_t *m = math_rig(nd, funcs[k].name, 1, NULL, NULL, &in, &out);
		double y = 0.0, want = funcs[k].fn(funcs[k].x);

		bt_buffer_write(in, "double", &funcs[k].x, 1);
		BT_OK(ubx_cblock_step(m));
		BT_CHECK(bt_buffer_read(out, "double", &y, 1) == 1);
		if (!(y == want))
			bt_fail(__FILE__, __LINE__, "%s(%g) = %.17g, expected %.17g", funcs[k].name, funcs[k].x, y,
				want);
	}
	ubx_node_destroy(nd);
}

/* Per-element mul/add and no output without new input. */
static void test_vectors(ubx_node_t *nd)
{
	static const double mul[] = { 1.0, -1.0 }, add[] = { 0.5, 10.0 }, x[] = { 4.0, 16.0 };
	ubx_block_t *m = bt_block(nd, "ubx/math_double", "m_vec");
	ubx_block_t *in = bt_buffer(nd, "in_vec", "double", 2, 2);
	ubx_block_t *out = bt_buffer(nd, "out_vec", "double", 2, 2);
	double y[2];

	bt_set_str(m, "func", "sqrt");
	bt_set_int(m, "data_len", 2);
	bt_set_doubles(m, "mul", mul, 2);
	bt_set_doubles(m, "add", add, 2);
	bt_connect(m, "x", in);
	bt_connect(m, "y", out);
	bt_run(m);
	bt_buffer_write(in, "double", x, 2);
	BT_OK(ubx_cblock_step(m));
	BT_CHECK(bt_buffer_read(out, "double", y, 2) == 2 && y[0] == 2.5 && y[1] == 6.0);
	BT_OK(ubx_cblock_step(m));
	BT_CHECK(bt_buffer_read(out, "double", y, 2) == 0);
}

/* A read of fewer elements than data_len: y has exactly those elements,
 * each with its own mul and add (a full-length write would pass the
 * previous sample's third element on; the wrong index its neighbour's). */
static void test_partial_read(ubx_node_t *nd)
{
	static const double mul[] = { 1.0, 10.0, 100.0 }, add[] = { 0.0, 1.0, 2.0 };
	static const double x3[] = { 1.0, 4.0, 9.0 }, x2[] = { 16.0, 25.0 };
	ubx_block_t *m = bt_block(nd, "ubx/math_double", "m_partial");
	ubx_block_t *in = bt_partial_buffer(nd, "in_partial", "double", 3, 2);
	ubx_block_t *out = bt_partial_buffer(nd, "out_partial", "double", 3, 2);
	double y[3] = { 0, 0, 0 };

	bt_set_str(m, "func", "sqrt");
	bt_set_int(m, "data_len", 3);
	bt_set_doubles(m, "mul", mul, 3);
	bt_set_doubles(m, "add", add, 3);
	bt_connect(m, "x", in);
	bt_connect(m, "y", out);
	bt_run(m);
	bt_buffer_write(in, "double", x3, 3);
	BT_OK(ubx_cblock_step(m));
	BT_CHECK(bt_buffer_read(out, "double", y, 3) == 3);
	BT_CHECK(y[0] == 1.0 && y[1] == 21.0 && y[2] == 302.0);
	bt_buffer_write(in, "double", x2, 2);
	BT_OK(ubx_cblock_step(m));
	y[2] = -1.0;
	BT_CHECK(bt_buffer_read(out, "double", y, 3) == 2);
	BT_CHECK(y[0] == 4.0 && y[1] == 51.0 && y[2] == -1.0);
}

/* Unconnected x (or an empty iblock): nothing is written; an unconnected
 * y is no error. */
static void test_unconnected(ubx_node_t *nd)
{
	ubx_block_t *m = bt_block(nd, "ubx/math_double", "m_alone");
	ubx_block_t *out = bt_buffer(nd, "out_alone", "double", 1, 2);
	ubx_block_t *n = bt_block(nd, "ubx/math_double", "m_no_out");
	ubx_block_t *in = bt_buffer(nd, "in_no_out", "double", 1, 2);
	double y, x = 2.0;

	bt_set_str(m, "func", "exp");
	bt_connect(m, "y", out);
	bt_run(m);
	BT_OK(ubx_cblock_step(m));
	BT_CHECK(bt_buffer_read(out, "double", &y, 1) == 0);
	bt_set_str(n, "func", "exp");
	bt_connect(n, "x", in);
	bt_run(n);
	bt_buffer_write(in, "double", &x, 1);
	BT_OK(ubx_cblock_step(n));
}

static void test_config_errors(ubx_node_t *nd)
{
	static const double three[] = { 1, 2, 3 };
	ubx_block_t *m = bt_block(nd, "ubx/math_double", "m_err");

	BT_CHECK(ubx_block_init(m) != 0); /* func is required */
	bt_set_str(m, "func", "sine");
	BT_ERR(ubx_block_init(m), UBX_ECONFIG_VALUE);
	BT_CHECK(bt_log_contains(nd, "config 'func': \"sine\", expected one of \"abs\", \"acos\""));
	bt_set_str(m, "func", "sin");
	bt_set_int(m, "data_len", 4);
	bt_set_doubles(m, "mul", three, 3);
	BT_ERR(ubx_block_init(m), UBX_ECONFIG_LEN);
	BT_CHECK(bt_log_contains(nd, "config 'mul': 3 values, expected 1 or data_len (4)"));
	BT_CHECK(m->state == UBX_STATE_PREINIT);
	bt_set_doubles(m, "mul", three, 1);
	bt_set_doubles(m, "add", three, 2);
	BT_ERR(ubx_block_init(m), UBX_ECONFIG_LEN);
	BT_CHECK(bt_log_contains(nd, "config 'add': 2 values, expected 1 or data_len (4)"));
	/* a prefix of a name is not that name */
	bt_set_doubles(m, "add", three, 1);
	bt_set_str(m, "func", "si");
	BT_ERR(ubx_block_init(m), UBX_ECONFIG_VALUE);
	{
		long zero = 0;

		bt_set_str(m, "func", "sin");
		BT_CHECK(ubx_config_set(m, "data_len", &zero, 1) != 0 || ubx_block_init(m) != 0);
		BT_CHECK(m->state == UBX_STATE_PREINIT);
	}
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_known_values(nd);
	test_every_function();
	test_vectors(nd);
	test_partial_read(nd);
	test_unconnected(nd);
	test_config_errors(nd);
	ubx_node_destroy(nd);
	return 0;
}
