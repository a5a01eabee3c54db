/* number.c: a double as JavaScript's String(x) writes it, so that the
 * catalog (docs/catalog.md) and the constraint messages read the same as
 * shared-schema's and blockdiagram's (which write numbers that way). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

/* Number::toString of ECMAScript (section 6.1.6.1.20): the shortest digits
 * that read back as x, laid out plainly for exponents -7 < e < 21, else as
 * d.ddde+X; NaN and infinities as "NaN", "Infinity", "-Infinity" (only C
 * data has them: JSON cannot carry them). */
void ubx__js_number(double x, char *buf, size_t size)
{
	char tmp[40], digits[20];
	int prec, exp10, k = 0, n, i;
	size_t at = 0;
	char *p;

	if (!isfinite(x)) {
		snprintf(buf, size, "%s", isnan(x) ? "NaN" : x > 0 ? "Infinity"
								   : "-Infinity");
		return;
	}
	if (x == 0) {
		snprintf(buf, size, "0");
		return;
	}
	for (prec = 1; prec <= 17; prec++) {
		snprintf(tmp, sizeof(tmp), "%.*e", prec - 1, x);
		if (strtod(tmp, NULL) == x)
			break;
	}
	/* tmp: [-]d[.ddd]e[+-]XX */
	for (p = tmp; *p && *p != 'e'; p++)
		if (*p >= '0' && *p <= '9')
			digits[k++] = *p;
	while (k > 1 && digits[k - 1] == '0')
		k--;
	digits[k] = '\0';
	exp10 = atoi(p + 1);
	n = exp10 + 1;

#define PUT(c) \
	do { \
		if (at + 1 < size) \
			buf[at++] = (c); \
	} while (0)
	if (x < 0)
		PUT('-');
	if (k <= n && n <= 21) {
		for (i = 0; i < k; i++)
			PUT(digits[i]);
		for (i = k; i < n; i++)
			PUT('0');
	} else if (0 < n && n <= 21) {
		for (i = 0; i < k; i++) {
			if (i == n)
				PUT('.');
			PUT(digits[i]);
		}
	} else if (-6 < n && n <= 0) {
		PUT('0');
		PUT('.');
		for (i = 0; i < -n; i++)
			PUT('0');
		for (i = 0; i < k; i++)
			PUT(digits[i]);
	} else {
		char e[16];

		PUT(digits[0]);
		if (k > 1) {
			PUT('.');
			for (i = 1; i < k; i++)
				PUT(digits[i]);
		}
		snprintf(e, sizeof(e), "e%c%d", n - 1 >= 0 ? '+' : '-', abs(n - 1));
		for (i = 0; e[i]; i++)
			PUT(e[i]);
	}
#undef PUT
	if (size > 0)
		buf[at] = '\0';
}

void ubx_number_text(double x, char *buf, size_t size)
{
	ubx__js_number(x, buf, size);
}
