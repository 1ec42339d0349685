# Programs built on the libraries.
add_subdirectory(dfnconvert)
