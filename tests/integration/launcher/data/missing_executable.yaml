name: bad
processes:
  - name: sub
    executable: msl_probe_sub
  - name: detector
    executable: msl_no_such_program
    depends_on: [sub]
