; Betty bent a straight wire into a hook to lift a bucket of food out of a vertical tube.
; A stick lies within reach too, but a stick cannot lift the bucket.
(define (problem wire-hook)
  (:domain tool-use)
  (:objects wire stick - tool bucket - container meat - food)
  (:init (beak-free)
         (in-reach wire) (in-reach stick)
         (pliable wire)
         (needs-hook bucket)
         (long-enough wire bucket) (long-enough stick bucket)
         (inside meat bucket))
  (:goal (eaten meat)))
