This is not XML at all.
{ "robot": [1, 2, 3 }
link base; joint j1 -> link1 ;; <<< >>> &&&
