# lcmtypes/lcmtypes.mk — weldtrack's LCM message types (lcmtypes/*.lcm):
#
#   C       lcm-gen -c  -> $(BUILD)/gen/lcmtypes/weldtrack_*.{c,h}
#           compiled    -> $(BUILD)/lib/libwtlcmtypes.a (and -asan), linked
#                          into weldtrack and every unit test together with the
#                          wheel's static liblcm.a
#   Java    lcm-gen -j + javac -> $(BUILD)/lcmtypes/weldtrack_types.jar
#                          (what lcm-spy needs on CLASSPATH to decode)
#   Python  lcm-gen -p  -> $(BUILD)/gen/python/weldtrack/ (tests, tools)
#
#   make spy            lcm-spy on $(LCM_URL) with the types jar
#
# Linking: the wheel's liblcm.a is position-independent and works, so LCM is
# linked statically: the binaries do not depend on where the venv lives (no
# rpath into .venv, no LD_LIBRARY_PATH); only GLib comes from the system.
include lcmtypes/lcm-env.mk

.PHONY: spy lcmtypes

$(LCM_GEN):
	@echo "lcmtypes: $(LCM_GEN) is missing: run 'make deps' (installs lcm==1.5.3 into $(VENV))" >&2; exit 1

$(LCM_GEN_STAMP): $(LCM_DEFS) lcmtypes/lcmtypes.mk | $(LCM_GEN)
	@rm -rf $(LCM_GEN_C_DIR) && mkdir -p $(LCM_GEN_C_DIR)
	$(LCM_GEN) -c --c-cpath $(LCM_GEN_C_DIR) --c-hpath $(LCM_GEN_C_DIR) --cinclude lcmtypes $(LCM_DEFS)
	@touch $@
$(LCM_GEN_C) $(LCM_GEN_H): $(LCM_GEN_STAMP) ;

LCMT_OBJS_rel  := $(patsubst $(BUILD)/gen/%.c,$(BUILD)/obj/rel/gen/%.o,$(LCM_GEN_C))
LCMT_OBJS_asan := $(patsubst $(BUILD)/gen/%.c,$(BUILD)/obj/asan/gen/%.o,$(LCM_GEN_C))
$(LCMT_OBJS_rel) $(LCMT_OBJS_asan): INC += -isystem $(LCM_INC)
$(LCMT_OBJS_rel) $(LCMT_OBJS_asan): $(LCM_GEN_STAMP)
# lcm-gen's decoder of an empty variable-length array (ctrl_cmd_t.job with
# job_size 0) calls memcpy(lcm_malloc(0) = NULL, src, 0): harmless, but UBSan's
# nonnull-attribute check aborts on it; the generated code is not ours to fix,
# so that one check is off for these objects only (wt_lcm_msg.c checks sizes).
$(LCMT_OBJS_asan): VAR_CFLAGS_asan += -fno-sanitize=nonnull-attribute

$(BUILD)/lib/libwtlcmtypes.a: $(LCMT_OBJS_rel)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
$(BUILD)/lib/libwtlcmtypes-asan.a: $(LCMT_OBJS_asan)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# linked as objects (the archive is for others): proto/lcm, which uses them,
# comes later on the link line (the layers' order, no --start-group)
HOST_EXTRA_OBJS      += $(LCMT_OBJS_rel)
HOST_EXTRA_OBJS_asan += $(LCMT_OBJS_asan)
HOST_EXTRA_LIBS      += $(LCM_LDLIBS)

# ---- Java: the jar lcm-spy decodes with
LCM_JAVA_DIR := $(BUILD)/gen/java
LCM_TYPES_JAR := $(BUILD)/lcmtypes/weldtrack_types.jar
$(LCM_TYPES_JAR): $(LCM_DEFS) lcmtypes/lcmtypes.mk | $(LCM_GEN)
	@rm -rf $(LCM_JAVA_DIR) && mkdir -p $(LCM_JAVA_DIR)/src $(LCM_JAVA_DIR)/classes $(@D)
	$(LCM_GEN) -j --jpath $(LCM_JAVA_DIR)/src $(LCM_DEFS)
	javac -nowarn -encoding UTF-8 -cp $(LCM_JAR) -d $(LCM_JAVA_DIR)/classes $(LCM_JAVA_DIR)/src/weldtrack/*.java
	jar cf $@.tmp -C $(LCM_JAVA_DIR)/classes weldtrack && mv $@.tmp $@

# ---- Python
LCM_PY_DIR := $(BUILD)/gen/python
LCM_PY_STAMP := $(LCM_PY_DIR)/weldtrack/.stamp
$(LCM_PY_STAMP): $(LCM_DEFS) lcmtypes/lcmtypes.mk | $(LCM_GEN)
	@rm -rf $(LCM_PY_DIR)/weldtrack && mkdir -p $(LCM_PY_DIR)
	$(LCM_GEN) -p --ppath $(LCM_PY_DIR) $(LCM_DEFS)
	@touch $@

lcmtypes: $(BUILD)/lib/libwtlcmtypes.a $(LCM_TYPES_JAR) $(LCM_PY_STAMP)
ALL_TARGETS += $(LCM_TYPES_JAR) $(LCM_PY_STAMP)

# ---- lcm-spy with every weldtrack type decodable
spy: $(LCM_TYPES_JAR)
	@scripts/spy.sh $(VENV) "$(abspath $(LCM_TYPES_JAR))" '$(LCM_URL)' # cad: a message, not a stack trace, without a display
