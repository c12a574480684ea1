# A line beginning with '%' is a YAML directive, which belongs before a document's '---'. Inside a
# document it starts another one; the YAML library's read-all-documents call returned empty
# documents for this file without end, until the process ran out of memory (found by fuzzing).
,tenon: 1
robots: {model: youbot, count: {xyz: [0, 0, 0.01]}}
  - name: join
    oUtput: frame
%   inputs:
      - {assembly: bar, pose: {xyz: [0, 0, 0.3]}}
      - {assembly: rodmbly: bar, pose: {xyz: [03]}}
