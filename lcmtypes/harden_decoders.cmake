# Run on each header lcm-gen writes (cmake -DHEADER=FILE -P harden_decoders.cmake).
# lcm-gen 1.3.1's C++ decoders size a vector from the count read off the wire before checking
# that its elements are there (a forged count of 2^31 allocates gigabytes), and assign a string
# of length -1 when the wire says 0 (std::length_error; a length of -2^31 overflows an int).
# Every array element and every string takes at least one byte on the wire, so a count above
# the bytes left, or a string length below 1, is rejected as undecodable before anything is
# allocated.
file(READ "${HEADER}" text)
string(REGEX MATCHALL "\\.resize\\(" resizes "${text}")
string(REGEX REPLACE
  "\n( +)this->([A-Za-z0-9_]+)\\.resize\\(this->([A-Za-z0-9_]+)\\);"
  "\n\\1if(this->\\3 < 0 || this->\\3 > maxlen - pos) return -1;\n\\1this->\\2.resize(this->\\3);"
  text "${text}")
string(REGEX REPLACE
  "if\\((__[A-Za-z0-9_]+) > maxlen - pos\\) return -1;"
  "if(\\1 < 1 || \\1 > maxlen - pos) return -1;"
  text "${text}")
# Every resize must have been guarded: a new lcm-gen that writes them otherwise must fail here.
# (Semicolons would split the matches into list elements: count on a copy without them.)
string(REPLACE ";" "," plain "${text}")
string(REGEX MATCHALL "> maxlen - pos\\) return -1,\n +this->[A-Za-z0-9_]+\\.resize\\(" guarded
       "${plain}")
list(LENGTH resizes n_resizes)
list(LENGTH guarded n_guarded)
if(NOT n_resizes EQUAL n_guarded)
  message(FATAL_ERROR "${HEADER}: ${n_resizes} vector resizes but ${n_guarded} guarded; "
                      "lcmtypes/harden_decoders.cmake does not know this lcm-gen's output")
endif()
file(WRITE "${HEADER}" "${text}")
