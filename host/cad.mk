# host/cad.mk — the host's C++ pieces and the install (issue 17, "cad"):
#   host/*.cpp        the URDF converter (liburdfdom) and the TOML job-file
#                     reader (toml++), linked into weldtrack and the unit tests;
#                     the INI reader uses inih (-linih)
#   bash completion   $(BUILD)/share/bash-completion/weldtrack, generated from
#                     host/commands.def and each command's --help
#   make install PREFIX=/usr/local [DESTDIR=]
#                     bin/weldtrack, lib/libwtfw.a (the firmware core, host
#                     float build) and, when built (make firmware-arm),
#                     lib/cortex-m4f/libwtfw.a, include/weldtrack/ (firmware
#                     headers + hal.h), lib/pkgconfig/weldtrack-fw.pc (and
#                     weldtrack-fw-cortex-m4f.pc), share/weldtrack/ (robots,
#                     scripts), the bash completion; make uninstall removes them
#   make embed-test   docs/embedding.md's worked example: install into
#                     $(BUILD)/stage, build examples/embed with pkg-config only,
#                     run a few hundred control cycles (in make test)

CAD_CXX_SRC   := $(sort $(wildcard host/*.cpp))
CAD_CXXFLAGS  := $(CXX_WARN) $(shell pkg-config --cflags urdfdom tomlplusplus 2>/dev/null)
CAD_LIBS      := $(shell pkg-config --libs urdfdom tomlplusplus 2>/dev/null || echo -lurdfdom_model -lconsole_bridge -ltomlplusplus) -linih
CAD_OBJS_rel  := $(patsubst %.cpp,$(BUILD)/obj/rel/%.o,$(CAD_CXX_SRC))
CAD_OBJS_asan := $(patsubst %.cpp,$(BUILD)/obj/asan/%.o,$(CAD_CXX_SRC))

$(BUILD)/obj/rel/host/%.o: host/%.cpp | $(BUILD)/gen/presets.c
	@mkdir -p $(@D)
	$(CXX) $(CAD_CXXFLAGS) $(OPT) $(INC) -DWT_SRC_DIR=\"$(CURDIR)\" -MMD -MP -c $< -o $@
$(BUILD)/obj/asan/host/%.o: host/%.cpp | $(BUILD)/gen/presets.c
	@mkdir -p $(@D)
	$(CXX) $(CAD_CXXFLAGS) -O1 -g $(SAN) $(INC) -DWT_SRC_DIR=\"$(CURDIR)\" -MMD -MP -c $< -o $@

HOST_LAYER_OBJS      += $(CAD_OBJS_rel)   # host code: in libwthost (sup: the link has no --start-group)
HOST_LAYER_OBJS_asan += $(CAD_OBJS_asan)
HOST_EXTRA_LIBS      += $(CAD_LIBS)
# the URDF test reads the file a second time with KDL's own parser
KDL_LIBS             += -Wl,--as-needed -lkdl_parser -Wl,--no-as-needed

# ---------------------------------------------------------------- completion
COMPLETION := $(BUILD)/share/bash-completion/weldtrack
$(COMPLETION): $(BUILD)/bin/weldtrack host/commands.def scripts/gen-completion.sh
	@mkdir -p $(@D)
	scripts/gen-completion.sh $(BUILD)/bin/weldtrack host/commands.def > $@.tmp && mv $@.tmp $@
ALL_TARGETS += $(COMPLETION)

# ---------------------------------------------------------------- install
PREFIX  ?= /usr/local
DESTDIR ?=
FW_HEADERS := $(sort $(wildcard firmware/wt_*.h) $(wildcard firmware/wt_*_decl.inc)) hal/hal.h
FW_HEADERS := $(filter-out firmware/wt_real_f32.h firmware/wt_real_f64.h,$(FW_HEADERS))
ARM_FW_LIB := $(BUILD)/arm/m4f/libwtfw.a

define pc_file
prefix=$(PREFIX)
includedir=$${prefix}/include/weldtrack
libdir=$${prefix}/lib$(1)

Name: weldtrack-fw$(2)
Description: weldtrack controller firmware core (C11, no heap/stdio/OS)$(3)
Version: 0.1
Cflags: -I$${includedir}$(4)
Libs: -L$${libdir} -lwtfw -lm
endef

.PHONY: install uninstall embed-test
install: $(BUILD)/bin/weldtrack $(BUILD)/lib/libwtfw.a $(COMPLETION)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include/weldtrack \
	  $(DESTDIR)$(PREFIX)/share/weldtrack/robots $(DESTDIR)$(PREFIX)/share/weldtrack/scripts \
	  $(DESTDIR)$(PREFIX)/share/bash-completion/completions
	install -m 755 $(BUILD)/bin/weldtrack $(DESTDIR)$(PREFIX)/bin/weldtrack
	install -m 644 $(BUILD)/lib/libwtfw.a $(DESTDIR)$(PREFIX)/lib/libwtfw.a
	install -m 644 $(FW_HEADERS) $(DESTDIR)$(PREFIX)/include/weldtrack/
	$(file >$(BUILD)/weldtrack-fw.pc,$(call pc_file,,,,))
	install -m 644 $(BUILD)/weldtrack-fw.pc $(DESTDIR)$(PREFIX)/lib/pkgconfig/weldtrack-fw.pc
	@if [ -f $(ARM_FW_LIB) ]; then \
	  install -d $(DESTDIR)$(PREFIX)/lib/cortex-m4f && install -m 644 $(ARM_FW_LIB) $(DESTDIR)$(PREFIX)/lib/cortex-m4f/libwtfw.a && \
	  echo "install: the Cortex-M4F build too (lib/cortex-m4f, weldtrack-fw-cortex-m4f.pc)"; \
	else echo "install: no Cortex-M4F build ($(ARM_FW_LIB)): make firmware-arm first to install it"; fi
	$(file >$(BUILD)/weldtrack-fw-cortex-m4f.pc,$(call pc_file,/cortex-m4f,-cortex-m4f, for Cortex-M4F (hard float), -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16))
	@if [ -f $(ARM_FW_LIB) ]; then install -m 644 $(BUILD)/weldtrack-fw-cortex-m4f.pc $(DESTDIR)$(PREFIX)/lib/pkgconfig/; fi
	install -m 644 $(ROBOTS) $(DESTDIR)$(PREFIX)/share/weldtrack/robots/
	install -m 755 scripts/plot_run.py scripts/dxf_points.py $(DESTDIR)$(PREFIX)/share/weldtrack/scripts/
	install -m 644 $(COMPLETION) $(DESTDIR)$(PREFIX)/share/bash-completion/completions/weldtrack
	@echo "installed into $(DESTDIR)$(PREFIX)"

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/weldtrack $(DESTDIR)$(PREFIX)/lib/libwtfw.a $(DESTDIR)$(PREFIX)/lib/cortex-m4f/libwtfw.a \
	  $(DESTDIR)$(PREFIX)/lib/pkgconfig/weldtrack-fw.pc $(DESTDIR)$(PREFIX)/lib/pkgconfig/weldtrack-fw-cortex-m4f.pc \
	  $(DESTDIR)$(PREFIX)/share/bash-completion/completions/weldtrack
	rm -rf $(DESTDIR)$(PREFIX)/include/weldtrack $(DESTDIR)$(PREFIX)/share/weldtrack

# ---------------------------------------------------------------- the embedding example
EMBED_STAGE := $(abspath $(BUILD)/stage)
embed-test:
	rm -rf $(EMBED_STAGE) $(BUILD)/embed
	$(MAKE) --no-print-directory install PREFIX=$(EMBED_STAGE) >/dev/null
	PKG_CONFIG_PATH=$(EMBED_STAGE)/lib/pkgconfig $(MAKE) --no-print-directory -C examples/embed \
	  OUT=$(abspath $(BUILD)/embed) WELDTRACK=$(EMBED_STAGE)/bin/weldtrack run
	bash tests/cli/embed_check.sh $(BUILD)/embed

TEST_STEPS += embed-test

-include $(CAD_OBJS_rel:.o=.d) $(CAD_OBJS_asan:.o=.d)
