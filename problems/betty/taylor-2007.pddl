; After Taylor et al. 2007 (Current Biology 17:1504), the meta-tool task: the meat in a box out of
; reach, the long stick in a toolbox that only the short stick reaches, the short stick free.
; World: taylor-2007.yaml.
(define (problem taylor-2007)
  (:domain betty)
  (:objects base short-stick long-stick meat)
  (:init (isBase base) (isTool short-stick) (isTool long-stick)
         (freeToBind base) (freeToBind short-stick) (freeToBind long-stick) (freeToBind meat)
         (freeToBeBound short-stick) (freeToBeBound long-stick) (freeToBeBound meat)
         (freeToBeUnbound base) (freeToBeUnbound short-stick) (freeToBeUnbound long-stick)
         (freeToBeUnbound meat)
         (= (total-cost) 0))
  (:goal (grabbed meat base))
  (:metric minimize (total-cost)))
