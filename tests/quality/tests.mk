# tests/quality — static analysis and line coverage, both `make test` steps:
#
#   analyze    cppcheck (warning, portability, performance) on firmware/,
#              hal/ and proto/: no findings allowed. A false positive is suppressed inline
#              (/* cppcheck-suppress ID */ on the line before) with its reason.
#   coverage   firmware/ compiled again with --coverage into $(COV_DIR), every
#              unit test relinked against it (its own objects and the host
#              libraries as `make unit` built them; $(BUILD)/bin/weldtrack stands
#              for all of those) and run; gcovr prints the
#              line coverage of every firmware file and fails below COV_MIN %.
#              (Only the unit tests count: the command-line tests are not
#              rerun for it, to keep `make test` short.)

COV_DIR := $(BUILD)/cov
COV_MIN ?= 90
COV_FW_OBJS := $(patsubst firmware/%.c,$(COV_DIR)/obj/firmware/%.o,$(FW_SRC))
COV_BINS := $(addprefix $(COV_DIR)/tests/,$(notdir $(basename $(UNIT_C) $(UNIT_CXX))))
COV_TLIB := $(call objs,rel,$(TESTLIB_SRC))

$(COV_DIR)/obj/firmware/%.o: firmware/%.c | $(BUILD)/gen/presets.c
	@mkdir -p $(@D)
	$(CC) $(FW_WARN) -O1 -g --coverage $(INC) -c $< -o $@
$(COV_DIR)/lib/libwtfw.a: $(COV_FW_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^
define cov_rule
$(COV_DIR)/tests/$(1): $(call objs,rel,$(2)) $(COV_TLIB) $(COV_DIR)/lib/libwtfw.a $(BUILD)/bin/weldtrack
	@mkdir -p $$(@D)
	$$(CXX) --coverage -o $$@ $$(call objs,rel,$(2)) $(COV_TLIB) $(BUILD)/lib/libwthost.a $$(HOST_EXTRA_OBJS) $(COV_DIR)/lib/libwtfw.a $$(HOST_EXTRA_LIBS) $$(KDL_LIBS) -lcmocka -lm -lpthread
endef
$(foreach t,$(UNIT_C) $(UNIT_CXX),$(eval $(call cov_rule,$(notdir $(basename $(t))),$(t))))

.PHONY: analyze coverage
analyze:
	cppcheck -q --enable=warning,portability,performance --std=c11 --inline-suppr -Ifirmware -Ihal -Iproto/common -Iproto/can \
	  -Iproto/lcm -I$(BUILD)/gen -Ihost -j2 --error-exitcode=1 --template='{file}:{line}: {severity}: {id}: {message}' firmware hal proto
	@echo "analyze: cppcheck on firmware/, hal/ and proto/: no findings"

coverage: $(COV_BINS) $(BUILD)/bin/weldtrack
	@find $(COV_DIR) -name '*.gcda' -delete
	@fails=""; for t in $(COV_BINS); do ( cd $(CURDIR) && $$t > $$t.log 2>&1 ) || fails="$$fails $$t"; done; \
	  if [ -n "$$fails" ]; then echo "coverage: unit tests failed:$$fails"; exit 1; fi
	gcovr -r . --filter 'firmware/' --sort-percentage --print-summary --fail-under-line $(COV_MIN) $(COV_DIR)/obj/firmware

TEST_STEPS += analyze coverage
