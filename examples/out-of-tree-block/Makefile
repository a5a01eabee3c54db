# The same block module built with pkg-config (ubx.pc of the install):
#   make                       -> deadband.so
#   UBX_MODULES=$PWD ubx-launch -c system.usc,deploy.usc
# PKG_CONFIG_PATH=PREFIX/lib/pkgconfig for an install outside /usr.
CFLAGS ?= -O2 -Wall -Wextra
UBX_CFLAGS := $(shell pkg-config --cflags ubx)
UBX_LIBS := $(shell pkg-config --libs ubx)

deadband.so: deadband.c
	$(CC) $(CFLAGS) -std=c11 -fPIC -fvisibility=hidden -shared $(UBX_CFLAGS) -o $@ $< $(UBX_LIBS) -lm

clean:
	rm -f deadband.so

.PHONY: clean
