# Table of contents (sphinx-external-toc, jb-book format).  Chapter numbers 1-6 match the thesis.
format: jb-book
root: intro
parts:
  - caption: Thesis chapters
    numbered: true
    chapters:
      - file: ch1
      - file: ch2
      - file: ch3
      - file: ch4
      - file: ch5
      - file: ch6
  - caption: Appendices
    chapters:
      - file: appendices
        sections:
          - file: appA
          - file: appB
          - file: appC
          - file: appD
  - caption: Reference
    chapters:
      - file: protocol
      - file: data
      - file: errata
        sections:
          - file: errata/ch2
          - file: errata/ch3
          - file: errata/ch4
          - file: errata/ch5
          - file: errata/appendices
      - file: scorecard
      - file: beyond
      - file: performance
      - file: api
      - file: references
