#!/usr/bin/env python3
# Longest function bodies under a folder (lines between the opening and the
# closing brace; lambdas inside count toward their function), longest first:
#   tests/tools/function_lengths.py services 10
import glob
import re
import sys
# Function bodies: a line ending in ") {" (or "const {" etc.) whose statement
# starts at indent 0 or 2 (namespace-level or class-level), to the "}" at that
# indent. Lambdas inside count toward the function.
res=[]
for f in sorted(glob.glob(sys.argv[1]+'/**/*.[ch]pp',recursive=True)):
    lines=open(f).read().split('\n')
    i=0
    while i<len(lines):
        s=lines[i].rstrip()
        if re.search(r'\)( const)?( override)?( noexcept)?( -> [^{]+)?\s*\{$',s):
            k=i
            while k>0 and lines[k-1].strip() and not lines[k-1].rstrip().endswith((';','}','{',':')) and not lines[k-1].strip().startswith(('//','#','template')): k-=1
            head=lines[k]
            ind=len(head)-len(head.lstrip())
            if ind<=2 and not re.match(r'^\s*(if|for|while|switch|else|do|namespace|class|struct|return|case)\b',head) and not head.lstrip().startswith(('}','[')):
                j=i+1
                while j<len(lines) and not re.match(r'^ {%d}\}'%ind,lines[j]): j+=1
                res.append((j-i-1,f,k+1,head.strip()[:70]))
                i=j
        i+=1
res.sort(reverse=True)
for r in res[:int(sys.argv[2])]: print(*r)
