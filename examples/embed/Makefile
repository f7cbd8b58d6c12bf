# examples/embed — a drive-controller project that links the weldtrack
# firmware core from an installed prefix, through pkg-config only
# (docs/embedding.md):
#   PKG_CONFIG_PATH=PREFIX/lib/pkgconfig make -C examples/embed WELDTRACK=PREFIX/bin/weldtrack run
OUT       ?= build
CC        ?= cc
WELDTRACK ?= weldtrack
PKG       ?= weldtrack-fw
CFLAGS    ?= -O2 -g
CFLAGS    += -std=c11 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Werror $(shell pkg-config --cflags $(PKG))
LDLIBS    += $(shell pkg-config --libs $(PKG))

.PHONY: all run clean
all: $(OUT)/drive
$(OUT)/robot.c:
	@mkdir -p $(@D)
	$(WELDTRACK) robot --robot rr_planar --emit-c my_robot > $@
$(OUT)/drive: main.c hal_mydrive.c hal_mydrive.h $(OUT)/robot.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -I. -o $@ main.c hal_mydrive.c $(OUT)/robot.c $(LDLIBS)
run: $(OUT)/drive
	$(OUT)/drive | tee $(OUT)/drive.log
clean:
	rm -rf $(OUT)
