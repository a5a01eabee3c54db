/* test_toolchain: proves the C11 build and CTest wiring with a real check
 * of the compiler's C11 features the runtime relies on (atomics, alignas). */
#include <stdalign.h>
#include <stdatomic.h>
#include <stdio.h>

int main(void)
{
	_Atomic unsigned long counter = 0;
	alignas(64) unsigned char line[64];

	atomic_fetch_add_explicit(&counter, 3, memory_order_relaxed);
	line[0] = (unsigned char)atomic_load(&counter);
	if (line[0] != 3 || ((unsigned long)(void *)line % 64) != 0) {
		fprintf(stderr, "toolchain: C11 atomics or alignas misbehave\n");
		return 1;
	}
	return 0;
}
