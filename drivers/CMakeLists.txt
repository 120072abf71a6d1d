netrec_add_subdirs()
