name: bad
processes:
  - name: a
    executable: msl_probe_sub
    depends_on: [b]

  - name: b
    executable: msl_probe_sub
    depends_on: [c]

  - name: c
    executable: msl_probe_sub
    depends_on:
      - {name: a, condition: healthy}
