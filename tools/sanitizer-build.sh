# Sourced by the sanitizer scripts: sanitizer_build TARGET... builds the targets into
# ./build-fuzz with clang, AddressSanitizer, UndefinedBehaviorSanitizer and libFuzzer's
# coverage instrumentation (-O1, line tables only, to keep the build short).
sanitizer_build() {
  local launcher=()
  if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" \
    -DGTAMP_SANITIZE=address,undefined -DGTAMP_FUZZ=ON -DGTAMP_VIEWER=OFF -DGTAMP_WERROR="${GTAMP_WERROR:-OFF}" \
    "${launcher[@]}" > build-fuzz.log 2>&1 || { cat build-fuzz.log; return 1; }
  ninja -C build-fuzz -j"${JOBS:-2}" "$@"
}

# new_delete_type_mismatch=0: Fast DDS 2.9 (uninstrumented) deletes its StatisticsReaderImpl
# through a DataReaderImpl pointer of another size in DataReader teardown; that check would stop
# every DDS test inside libfastrtps, and it can only report sized deletes of a mismatched type.
# allow_user_segv_handler=1: the mesh reader's child process resets its crash handlers so that a
# crash inside assimp ends it at once (Mesh::parse); without this ASan keeps its own handler.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0:allow_user_segv_handler=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$PWD/tools/sanitizer/lsan.supp:print_suppressions=0"
