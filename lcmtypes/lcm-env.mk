# lcmtypes/lcm-env.mk — where the LCM of the PyPI wheel (lcm==1.5.3 in $(VENV))
# keeps its tools, headers, libraries and jars. Included by lcmtypes/lcmtypes.mk
# and hal/lcm/backend.mk (whichever the Makefile reads first defines it).
# Debian's liblcm (1.3.1) is never used: its lcm-spy cannot start.
ifndef WT_LCM_ENV_MK
WT_LCM_ENV_MK := 1

# site-packages of the venv that holds the lcm wheel (empty before `make deps`)
LCM_SP     := $(patsubst %/lcm/__init__.py,%,$(firstword $(wildcard $(VENV)/lib/python3*/site-packages/lcm/__init__.py)))
LCM_GEN    := $(VENV)/bin/lcm-gen
LCM_INC    := $(LCM_SP)/include
LCM_LIBA   := $(LCM_SP)/lib/liblcm.a
LCM_JAVA   := $(LCM_SP)/share/java
LCM_JAR    := $(LCM_JAVA)/lcm.jar
# the tools themselves (bin/lcm-logger etc. in the venv are Python wrappers
# that do not pass signals on)
LCM_BIN    := $(LCM_SP)/bin
# The wheel's liblcm needs GLib, which it does not carry (manylinux allows
# libglib-2.0.so.0 from the system: Debian's libglib2.0-0). Link the runtime
# soname directly, so no -dev package is needed.
LCM_LDLIBS := $(LCM_LIBA) -l:libglib-2.0.so.0 -lpthread

LCM_URL ?= udpm://239.255.76.67:7667?ttl=0

# The types, one per lcmtypes/*.lcm, all in package weldtrack.
LCM_DEFS   := $(sort $(wildcard lcmtypes/*.lcm))
LCM_TYPES  := $(basename $(notdir $(LCM_DEFS)))
LCM_GEN_C_DIR := $(BUILD)/gen/lcmtypes
LCM_GEN_C  := $(patsubst %,$(LCM_GEN_C_DIR)/weldtrack_%.c,$(LCM_TYPES))
LCM_GEN_H  := $(patsubst %,$(LCM_GEN_C_DIR)/weldtrack_%.h,$(LCM_TYPES))
LCM_GEN_STAMP := $(LCM_GEN_C_DIR)/.stamp
endif
