/* test_number.c: ubx_number_text (number.c) writes a double as ECMAScript's
 * Number::toString does (section 6.1.6.1.20), the way shared-schema and
 * blockdiagram write numbers: the shortest digits that read back, plain for
 * decimal exponents -7 < e < 21, d.ddde+X outside. Each expected text is
 * what String(x) gives in JavaScript. */
#include <math.h>
#include <string.h>

#include "testutil.h"

static const struct {
	double x;
	const char *text;
} cases[] = {
	{ 0.0, "0" },
	{ -0.0, "0" }, /* String(-0) is "0" */
	{ 1, "1" },
	{ -1, "-1" },
	{ 100, "100" },
	{ 1.5, "1.5" },
	{ -0.5, "-0.5" },
	{ 0.1, "0.1" },
	{ 0.1 + 0.2, "0.30000000000000004" }, /* 17 digits: the shortest that read back */
	{ 123.456, "123.456" },
	{ 12345.6789, "12345.6789" },
	{ 1e20, "100000000000000000000" },                    /* exponent 20: still plain */
	{ 123456789012345680000.0, "123456789012345680000" }, /* 21 digits, 17 significant */
	{ 1e21, "1e+21" },                                    /* exponent 21: d.ddde+X */
	{ 1.5e21, "1.5e+21" },
	{ -2.5e22, "-2.5e+22" },
	{ 1e-6, "0.000001" }, /* exponent -6: still plain */
	{ 0.000123, "0.000123" },
	{ 1e-7, "1e-7" }, /* exponent -7: d.ddde-X */
	{ 1.25e-7, "1.25e-7" },
	{ -2.5e-7, "-2.5e-7" },
	{ 5e-324, "5e-324" },
	{ 1.7976931348623157e308, "1.7976931348623157e+308" },
	{ NAN, "NaN" },
	{ INFINITY, "Infinity" },
	{ -INFINITY, "-Infinity" },
};

int main(void)
{
	char buf[64];
	int failed = 0;

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		memset(buf, 'x', sizeof(buf));
		ubx_number_text(cases[i].x, buf, sizeof(buf));
		if (strcmp(buf, cases[i].text) != 0) {
			fprintf(stderr, "ubx_number_text(%.17g) = \"%s\", expected \"%s\"\n", cases[i].x, buf,
				cases[i].text);
			failed = 1;
		}
	}
	CHECK(!failed);
	/* A short buffer gets what fits, terminated; size 0 is not written. */
	ubx_number_text(-12345.5, buf, 5);
	CHECK(strcmp(buf, "-123") == 0);
	ubx_number_text(1.25e-7, buf, 3);
	CHECK(strcmp(buf, "1.") == 0);
	ubx_number_text(1, buf, 1);
	CHECK(buf[0] == '\0');
	buf[0] = 'k';
	ubx_number_text(1, buf, 0);
	CHECK(buf[0] == 'k');
	printf("test_number: ok\n");
	return 0;
}
