# Fails when an x86-64-v3 object of the ray caster defines an external symbol outside
# its own namespace (detail/isa.h): such a symbol, say an inline function of a header
# that GCC chose not to inline, is shared at link time with the baseline objects, and the
# linker may keep the AVX2 copy for code that must run on any x86-64.
# cmake -DNM=nm -DOBJECTS=a.o;b.o -DNAMESPACE=fovea::instruments::volume::detail::x86_64_v3
#       -DSTAMP=file -P check_isa_symbols.cmake

# Mangled names are matched, not demangled ones (which lead with the return type of a
# function template): _Z, then an optional special name (vtable, typeinfo, guard
# variable, thread-local wrapper) or local-entity prefix, N and the qualifiers of a
# member function, then the namespace's components as <length><name>.
set(components "")
string(REPLACE "::" ";" parts "${NAMESPACE}")
foreach(part IN LISTS parts)
  string(LENGTH "${part}" length)
  string(APPEND components "${length}${part}")
endforeach()
set(inside "^_Z(T[VITSHW]|GV)?Z?N[rVKRO]*${components}")

foreach(object IN LISTS OBJECTS)
  execute_process(COMMAND ${NM} --extern-only --defined-only ${object}
    OUTPUT_VARIABLE listing RESULT_VARIABLE failed)
  if(failed)
    message(FATAL_ERROR "${NM} could not read ${object}")
  endif()
  string(REPLACE "\n" ";" lines "${listing}")
  foreach(line IN LISTS lines)
    # "<address> <type> <name>"
    if(NOT line MATCHES "^[0-9a-f]+ [A-Za-z] (.*)$")
      continue()
    endif()
    set(name "${CMAKE_MATCH_1}")
    # DW.ref.__gxx_personality_v0 is data (a pointer to the exception personality
    # routine) that sanitizer builds emit in every object, whatever its ISA.
    if(NOT name MATCHES "${inside}" AND NOT name MATCHES "^DW\\.ref\\.")
      message(FATAL_ERROR "${object} defines ${name} (c++filt demangles it) outside "
        "${NAMESPACE}: an x86-64-v3 copy that baseline code could link to. Inline it, or "
        "move it into the namespace of detail/isa.h.")
    endif()
  endforeach()
endforeach()
file(TOUCH ${STAMP})
