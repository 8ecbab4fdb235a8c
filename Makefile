# Fovea: the commands a new user runs are `make demo` and `make test`.
# Both install what they need first (`make deps`, Debian packages through apt-get).

BUILD      ?= build
BUILD_TYPE ?= Release
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=
PREFIX     ?= /usr/local

# Everything `make demo` and `make test` need, including the real test peers
# (vcan VM, can-utils, python-can, pymodbus, mbpoll, socat).
DEPS := cmake ninja-build g++ pkg-config qt6-base-dev qt6-svg-dev libgl-dev libboost-dev \
        libboost-serialization-dev \
        libmodbus-dev libglm-dev libtomlplusplus-dev libfmt-dev zlib1g-dev libpng-dev \
        libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev \
        qemu-system-x86 linux-image-amd64 busybox-static can-utils kmod cpio \
        python3-can python3-pymodbus python3-serial-asyncio mbpoll socat \
        fonts-dejavu-core clang-format libcli11-dev chromium \
        libmosquitto-dev libprotobuf-dev protobuf-compiler nlohmann-json3-dev \
        mosquitto mosquitto-clients python3-paho-mqtt python3-protobuf openssl iproute2 bsdutils
# libpng-dev: PNG files of the volume renderer (instruments/volume/png.h).
# clang-format: the format_check test (make format fixes what it finds).
# libcli11-dev: the command line (CLI11, header-only).
# libmosquitto-dev, libprotobuf-dev, protobuf-compiler, nlohmann-json3-dev: Sparkplug B
# (the MQTT client, the payload codec, the STATE message); mosquitto, mosquitto-clients,
# python3-paho-mqtt, python3-protobuf, openssl: its test peers (a broker on loopback,
# independent clients, a self-made CA).
# iproute2: `ss`, which the security tests ask for listening sockets.
# chromium: the replay report test loads the HTML in headless Chromium.
# bsdutils: script(1), a pseudo-terminal for the progress-line tests (fovea index, convert).
# fonts-dejavu-core: the instruments' one font (DejaVu Sans), so golden images match.
# Peers that only `make bench` compares against.
# xvfb: VTK's render window needs an X server even off screen (the volume bench starts one).
BENCH_DEPS := libopencv-dev libvtk9-dev xvfb python3-can python3-pymodbus

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all build configure deps bench-deps demo test bench fuzz sanitize sanitize-core soak \
        install clean format

all: build

$(BUILD)/build.ninja:
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_ARGS)

configure: $(BUILD)/build.ninja

build: configure
	cmake --build $(BUILD) -j $(JOBS)

define install_missing
	@missing=$$(for p in $(1); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null \
	    | grep -q 'install ok installed' || echo $$p; done | sort -u | tr '\n' ' '); \
	if [ -n "$$missing" ]; then \
	    echo "make deps: installing $$missing"; \
	    $(SUDO) apt-get update -qq && \
	    $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "make deps: all $(words $(1)) packages present"; fi
endef

deps:
	$(call install_missing,$(DEPS))

bench-deps: deps
	$(call install_missing,$(BENCH_DEPS))

demo: deps build
	$(BUILD)/bin/fovea

test: deps build
	cd $(BUILD) && ctest -LE bench --output-on-failure -j $(JOBS) --timeout 900

# The peers are looked for again (a configure before bench-deps cached them as not found),
# and a peer that cannot be found fails the configure.
bench: bench-deps configure
	cmake -S . -B $(BUILD) -DFOVEA_BENCH_PEERS=ON -UOpenCV_DIR -UVTK_DIR -UMPI_C_FOUND
	cmake --build $(BUILD) -j $(JOBS)
	@mkdir -p $(BUILD)/bench && rm -f $(BUILD)/bench/results.tsv
	cd $(BUILD) && ctest -L bench --output-on-failure -j 1 --timeout 1800 > bench/ctest.log || (cat bench/ctest.log; exit 1)
	@echo; column -t -s '	' $(BUILD)/bench/results.tsv

# Every libFuzzer harness (tests/fuzz/targets.tsv) until FUZZ_RUNS executions, at most
# FUZZ_SECONDS each, FUZZ_JOBS harnesses at once (default: one per core; each its own
# process and build/fuzz/<harness>.log); results in build/fuzz/results.tsv, in targets.tsv
# order (14 harnesses on 2 cores: at most 7 x FUZZ_SECONDS, 70 minutes). Separate from
# `make test`, which runs the same harnesses briefly.
FUZZ_RUNS    ?= 1000000
FUZZ_SECONDS ?= 600
FUZZ_JOBS    ?= $(shell nproc)
fuzz: deps
	FUZZ_RUNS=$(FUZZ_RUNS) FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_JOBS=$(FUZZ_JOBS) tests/fuzz/run_fuzz.sh full $(BUILD)/fuzz $(BUILD)/fuzz/results.tsv; \
	  status=$$?; column -t -s '	' $(BUILD)/fuzz/results.tsv; exit $$status

# Long runs against faults, load and bad input (tests/soak/run_soak.sh), about 35 minutes
# (the 30-minute flood runs beside the parts that need no VM);
# figures in build/soak/results.tsv. SOAK_PARTS picks parts, FOVEA_SOAK_SCALE=0.05 shortens.
SOAK_PARTS ?=
soak: deps configure
	cmake --build $(BUILD) -j $(JOBS) --target fovea fovea_soak_driver can_vm_tests
	tests/soak/run_soak.sh $(BUILD) $(SOAK_PARTS); status=$$?; \
	  column -t -s '	' $(BUILD)/soak/results.tsv; exit $$status

# AddressSanitizer + UndefinedBehaviorSanitizer in their own build folders, with line
# tables for the reports. `make sanitize` runs the whole suite so, at -O2 (at -O1 GCC
# leaves glm::min out of line in the x86-64-v3 ray caster, which its symbol check
# refuses); `make sanitize-core` (CI) only the unit tests below the engine (ctest label
# core), which build no ray caster, at -O1: a third less compile time, which CI's cold
# build needs.
SANITIZE_BUILD      ?= build-asan
SANITIZE_CORE_BUILD ?= build-asan-core
SANITIZE_ARGS = -DFOVEA_SANITIZE=address,undefined -DFOVEA_BUILD_BENCH=OFF \
                -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O$(1) -g1 -DNDEBUG"

$(SANITIZE_BUILD)/build.ninja:
	cmake -S . -B $(SANITIZE_BUILD) -G Ninja $(call SANITIZE_ARGS,2) $(CMAKE_ARGS)

$(SANITIZE_CORE_BUILD)/build.ninja:
	cmake -S . -B $(SANITIZE_CORE_BUILD) -G Ninja $(call SANITIZE_ARGS,1) $(CMAKE_ARGS)

sanitize: deps $(SANITIZE_BUILD)/build.ninja
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && ctest -LE bench --output-on-failure -j $(JOBS) --timeout 1800

sanitize-core: deps $(SANITIZE_CORE_BUILD)/build.ninja
	cmake --build $(SANITIZE_CORE_BUILD) -j $(JOBS) --target core_tests
	cd $(SANITIZE_CORE_BUILD) && ctest -L core --output-on-failure -j $(JOBS) --timeout 900

install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

format:
	git ls-files --cached --others --exclude-standard '*.h' '*.cpp' | xargs clang-format -i

clean:
	rm -rf $(BUILD)
