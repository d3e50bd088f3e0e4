# GNU make rules that build one OpenFOAM application the way wmake does, against Debian's
# OpenFOAM v1912 (libraries in /usr/lib, headers from the source package), and link it with
# the Rust static library of vpm-bridge. Driven by scripts/build-openfoam.sh; by hand:
#
#   make -f $PWD/openfoam-bridge/solvers/build.mk -C openfoam-bridge/solvers/<solver> \
#        LIB_SRC=/opt/vpm/openfoam-src/openfoam-OpenFOAM-v1912.200626/src \
#        RUST_LIB=/abs/path/libvpm_bridge.a BIN_DIR=/abs/path/openfoam-bridge/bin
#
# Like wmake, it reads the solver's Make/files (sources, one per line, and EXE = ...) and
# Make/options (EXE_INC, EXE_LIBS) through `cpp -traditional-cpp`. Every source listed in
# Make/files (.C/.cpp/.cc/.cxx, relative to the solver folder, '../..' allowed; variables
# VPM_BRIDGE_DIR = openfoam-bridge/, VPM_BRIDGE_INC = openfoam-bridge/include, LIB_SRC,
# FOAM_USER_APPBIN = BIN_DIR) is compiled; objects and gcc depfiles (-MMD -MP) go to Make/$(WM_OPTIONS)/, so
# a source or header change recompiles what includes it, a Make/options or Make/files
# change recompiles everything, and a new Rust .a only relinks.

MAKE_DIR    := Make
WM_OPTIONS  := linux64GccDPInt32Opt
OBJ_DIR     := $(MAKE_DIR)/$(WM_OPTIONS)
THIS_MK     := $(abspath $(lastword $(MAKEFILE_LIST)))
BRIDGE_DIR  := $(abspath $(dir $(THIS_MK))/..)

ifeq ($(strip $(LIB_SRC)),)
$(error LIB_SRC (OpenFOAM's src/ with lnInclude folders) is not set)
endif
ifeq ($(strip $(RUST_LIB)),)
$(error RUST_LIB (path of libvpm_bridge.a) is not set)
endif
BIN_DIR          ?= $(BRIDGE_DIR)/bin
FOAM_LIBBIN      ?= /usr/lib
# What Make/files and Make/options may refer to (besides LIB_SRC).
FOAM_USER_APPBIN := $(BIN_DIR)
FOAM_APPBIN      := $(BIN_DIR)
VPM_BRIDGE_DIR   := $(BRIDGE_DIR)
VPM_BRIDGE_INC   := $(BRIDGE_DIR)/include

# --- ABI and flags: must match Debian's build (WM_LABEL_SIZE=32, DP, Opt) -----------------
GFLAGS      := -DOPENFOAM=1912 -DWM_DP -DWM_LABEL_SIZE=32
CXX         := g++ -std=c++11
CPP         := cpp -traditional-cpp $(GFLAGS)
c++ARCH     := -m64 -pthread
c++WARN     := -Wall -Wextra -Wold-style-cast -Wnon-virtual-dtor -Wno-unused-parameter \
               -Wno-invalid-offsetof -Wno-attributes -Wno-unknown-pragmas $(FOAM_EXTRA_CXXFLAGS)
c++OPT      := -O3
ptFLAGS     := -DNoRepository -ftemplate-depth-100
PROJECT_INC := -I$(LIB_SRC)/OpenFOAM/lnInclude -I$(LIB_SRC)/OSspecific/POSIX/lnInclude
PROJECT_LIBS:= -lOpenFOAM -ldl
# What the Rust standard library needs (rustc --print native-static-libs).
RUST_NATIVE := -lgcc_s -lutil -lrt -lpthread -lm -ldl

# --- Make/files and Make/options, preprocessed as wmake does ------------------------------
# Regenerated at every run (two cpp calls, milliseconds); a file is only replaced when its
# content changed, so its time stamp can trigger recompilation.
ifeq ($(wildcard $(MAKE_DIR)/files),)
$(error $(CURDIR)/Make/files does not exist)
endif
ifeq ($(wildcard $(MAKE_DIR)/options),)
$(error $(CURDIR)/Make/options does not exist)
endif
HASH := \#
define UPDATE_IF_CHANGED
if cmp -s $(1).tmp $(1); then rm -f $(1).tmp; else mv $(1).tmp $(1); fi
endef
GEN_STATUS := $(shell set -e; mkdir -p $(OBJ_DIR); \
  $(CPP) $(MAKE_DIR)/options | sed -e 's@   *@ @g' > $(OBJ_DIR)/options.mk.tmp; \
  $(call UPDATE_IF_CHANGED,$(OBJ_DIR)/options.mk); \
  $(CPP) $(MAKE_DIR)/files | sed -e 's@   *@ @g' > $(OBJ_DIR)/files.cpp; \
  { sed -n -e '/=/p' $(OBJ_DIR)/files.cpp; echo "SOURCE = \\"; \
    sed -e '/=/d; /^$(HASH)/d; /^[ \t]*$$/d' -e 's@[ \t]*$$@ \\@' $(OBJ_DIR)/files.cpp; \
    echo ""; } > $(OBJ_DIR)/files.mk.tmp; \
  rm -f $(OBJ_DIR)/files.cpp; \
  $(call UPDATE_IF_CHANGED,$(OBJ_DIR)/files.mk); echo ok)
ifneq ($(GEN_STATUS),ok)
$(error could not preprocess $(CURDIR)/Make/files or Make/options with cpp)
endif

include $(OBJ_DIR)/options.mk
include $(OBJ_DIR)/files.mk

ifeq ($(strip $(EXE)),)
$(error $(CURDIR)/Make/files defines no EXE = ...)
endif
ifeq ($(strip $(SOURCE)),)
$(error $(CURDIR)/Make/files lists no source file)
endif
BAD_SOURCE := $(filter-out %.C %.cpp %.cc %.cxx,$(SOURCE))
ifneq ($(BAD_SOURCE),)
$(error unsupported source type in Make/files: $(BAD_SOURCE))
endif
MISSING := $(strip $(foreach s,$(SOURCE),$(if $(wildcard $(s)),,$(s))))
ifneq ($(MISSING),)
$(error $(CURDIR)/Make/files lists sources that do not exist: $(MISSING))
endif

LIB_HEADER_DIRS := $(EXE_INC) -IlnInclude -I. $(PROJECT_INC)
c++FLAGS    := $(c++ARCH) $(GFLAGS) $(c++WARN) $(c++OPT) $(ptFLAGS) $(LIB_HEADER_DIRS) -fPIC
# Object of a source: its path below Make/$(WM_OPTIONS)/, with '..' turned into '__' so
# that sources outside the solver folder (e.g. ../../splitVelocity/splitVelocity.C) keep
# their objects inside it.
obj_of       = $(OBJ_DIR)/$(subst ..,__,$(patsubst /%,_abs_/%,$(basename $(1)))).o
OBJECTS     := $(foreach s,$(SOURCE),$(call obj_of,$(s)))
ifneq ($(words $(OBJECTS)),$(words $(sort $(OBJECTS))))
$(error two sources of Make/files map to the same object: $(SOURCE))
endif

.DEFAULT_GOAL := all
.PHONY: all clean print-exe
all: $(EXE)

print-exe:
	@echo $(EXE)

# Objects depend on the flags: a change of Make/options, Make/files or this file rebuilds.
define COMPILE_RULE
$(call obj_of,$(1)): $(1) $(OBJ_DIR)/options.mk $(OBJ_DIR)/files.mk $(THIS_MK)
	@mkdir -p $$(@D)
	@echo "    compile $(abspath $(1))"
	@$$(CXX) $$(c++FLAGS) -MMD -MP -MF $$(@:.o=.d) -MT $$@ -c $(1) -o $$@
endef
$(foreach s,$(SOURCE),$(eval $(call COMPILE_RULE,$(s))))

LINK_CMD := $(CXX) $(c++FLAGS) -Xlinker --add-needed -Xlinker --no-as-needed \
    $(OBJECTS) -L$(FOAM_LIBBIN) $(EXE_LIBS) $(RUST_LIB) $(RUST_NATIVE) $(PROJECT_LIBS) -lm
# The link command (e.g. another RUST_LIB or EXE) is recorded: a change relinks.
LINK_STATUS := $(shell mkdir -p $(OBJ_DIR); echo '$(subst ','\'',$(LINK_CMD) -o $(EXE))' \
  > $(OBJ_DIR)/link.cmd.tmp; $(call UPDATE_IF_CHANGED,$(OBJ_DIR)/link.cmd); echo ok)

$(EXE): $(OBJECTS) $(RUST_LIB) $(OBJ_DIR)/link.cmd
	@mkdir -p $(@D)
	@echo "    link    $@"
	@$(LINK_CMD) -o $@.tmp && mv $@.tmp $@

clean:
	rm -rf $(OBJ_DIR) $(EXE)

-include $(OBJECTS:.o=.d)
